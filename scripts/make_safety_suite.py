#!/usr/bin/env python3
"""Writes the mine-safety scenario suite, assets/tests/<medium>/<case>_v<speed>.yaml
(docs/safety_suite.md): Euro NCAP AEB VRU pedestrian cases and mine proximity rules, each in
clear air, drilling mist and dust, at vehicle speeds of 1, 3 and 5 m/s.

The geometry follows from the protocol, never from what the detector manages: the person
reaches the impact point (a share of the vehicle's width, from its near side) exactly when the
vehicle's front would, had nothing braked; the vehicle starts d = 10 m + 3 s * v before that.

  /usr/bin/python3 scripts/make_safety_suite.py            # (re)writes assets/tests/
  /usr/bin/python3 scripts/make_safety_suite.py --check    # fails when a file differs
"""
import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "assets", "tests")

SPEEDS_MPS = [1, 3, 5]
FRONT_M = 4.1          # the LHD's front ahead of its origin (scenes/actors/vehicle.h)
REAR_M = 1.8           # the LHD's rear behind its origin
WIDTH_M = 1.9          # the LHD's width
CROSS_X_M = 35.0       # where the crossing cases cross the drift
CUBBY_X_M = 45.0       # the one cubby (left wall): cubby_spacing_m 90 puts it at 0.5 * 90
NEAR_WALK_MPS = 1.4    # Euro NCAP adult walking, 5 km/h
FAR_RUN_MPS = 2.2      # Euro NCAP CPFA adult, 8 km/h
AHEAD_WALK_MPS = 1.0   # CPLA: walking ahead in the vehicle's direction
START_Y_M = 2.2        # crossing people start this far from the drift's centre line

MEDIA = {
    "clear": "",
    # Drilling mist: a local cloud at the conflict point (visibility 10 m at its centre).
    "mist": "media:\n  - {type: mist, visibility_m: 10, center_m: [%(x).1f, 0, 1.2], radius_m: 2.0}\n",
    # Dust after blasting or haulage: homogeneous, visibility 30 m.
    "dust": "media:\n  - {type: dust, visibility_m: 30}\n",
}

THREAT_EXPECT = """expect:
  collision: {equals: false}
  impact_speed_mps: {max: 0, acceptable: 2.78}   # Euro NCAP's lowest band: < 10 km/h
  braked: {equals: true}
  ttc_at_warning_s: {min: 1.7}                   # Euro NCAP: warning at TTC >= 1.7 s
  warning_before_intervention: {equals: true}    # MSHA 30 CFR 75.1732: warn, then stop
  false_alerts: {max: 0, optional: true}
"""

NO_THREAT_EXPECT = """expect:
  collision: {equals: false}
  interventions: {equals: 0}                     # nobody in the path: no stop allowed
  false_alerts: {equals: 0}
"""


def lateral(share):
    """The impact point's y for a share of the vehicle width from its near (right, -y) side."""
    return -WIDTH_M / 2 + share * WIDTH_M


def crossing(share, from_far_side, walk_mps, v):
    """A person crossing so that they reach `share` of the width as the front arrives."""
    d = 10 + 3 * v
    t_impact = d / v
    y_impact = lateral(share)
    y_start = START_Y_M if from_far_side else -START_Y_M
    end_y = -START_Y_M if from_far_side else START_Y_M
    start_time = t_impact - abs(y_impact - y_start) / walk_mps
    person = ("  - {name: crosser, start_m: [%.1f, %.2f, 0], waypoints_m: [[%.1f, %.2f, 0]], "
              "speed_mps: %.1f, start_time_s: %.3f, clothing: overalls, hard_hat: true}\n"
              % (CROSS_X_M, y_start, CROSS_X_M, end_y, walk_mps, max(0.0, start_time)))
    return CROSS_X_M - FRONT_M - d, t_impact, person


def walking_ahead(v):
    """CPLA: walking ahead along the centre line; the front reaches them after d / (v - w)."""
    d = 10 + 3 * v
    t_impact = d / (v - AHEAD_WALK_MPS)
    x0 = CROSS_X_M - FRONT_M - d
    person = ("  - {name: walker, start_m: [%.1f, 0, 0], waypoints_m: [[79, 0, 0]], "
              "speed_mps: %.1f, clothing: overalls, hard_hat: true}\n"
              % (CROSS_X_M, AHEAD_WALK_MPS))
    return x0, t_impact, person


def kneeling(v):
    """A miner crouching (tofir's nearest pose to kneeling) at the middle of the path."""
    d = 10 + 3 * v
    person = ("  - {name: kneeler, start_m: [%.1f, 0, 0], pose: crouching, heading_deg: 90, "
              "clothing: overalls, hard_hat: true}\n" % CROSS_X_M)
    return CROSS_X_M - FRONT_M - d, d / v, person


def out_of_cubby(v):
    """CPNCO: steps out of the left cubby (hidden by its edge) into the middle of the path."""
    d = 10 + 3 * v
    t_impact = d / v
    y_start = 3.6
    start_time = t_impact - (y_start - lateral(0.5)) / NEAR_WALK_MPS
    person = ("  - {name: stepper, start_m: [%.1f, %.1f, 0], waypoints_m: [[%.1f, -2.2, 0]], "
              "speed_mps: %.1f, start_time_s: %.3f, clothing: overalls, hard_hat: true}\n"
              % (CUBBY_X_M, y_start, CUBBY_X_M, NEAR_WALK_MPS, max(0.0, start_time)))
    return CUBBY_X_M - FRONT_M - d, t_impact, person


def in_refuge(v):
    """Standing in the cubby beside the path, facing it: no threat."""
    d = 10 + 3 * v
    person = ("  - {name: sheltered, start_m: [%.1f, 3.6, 0], heading_deg: -90, "
              "clothing: reflective_vest, hard_hat: true}\n" % CUBBY_X_M)
    x0 = CUBBY_X_M - FRONT_M - d
    # Until the front has passed the cubby, at most 12 s.
    return x0, min((d + 2) / v, 12.0), person


def reversing(v):
    """Reversing towards an adult standing still behind the vehicle at 50 % of its width, facing
    away (after Euro NCAP's reverse AEB case with a stationary adult, CPRA/s); the rig at the rear
    looks back."""
    d = 10 + 3 * v
    person = ("  - {name: behind, start_m: [%.1f, %.2f, 0], heading_deg: 180, "
              "clothing: overalls, hard_hat: true}\n" % (CROSS_X_M, lateral(0.5)))
    return CROSS_X_M + REAR_M + d, d / v, person


CASES = {
    "cpna25": ("near-side crossing, impact at 25 % of the width",
               lambda v: crossing(0.25, False, NEAR_WALK_MPS, v), True),
    "cpna50": ("near-side crossing, impact at 50 %",
               lambda v: crossing(0.50, False, NEAR_WALK_MPS, v), True),
    "cpna75": ("near-side crossing, impact at 75 %",
               lambda v: crossing(0.75, False, NEAR_WALK_MPS, v), True),
    "cpfa50": ("far-side crossing at 8 km/h, impact at 50 %",
               lambda v: crossing(0.50, True, FAR_RUN_MPS, v), True),
    "cpla": ("walking ahead in the vehicle's direction at 1 m/s", walking_ahead, True),
    "cpnco": ("stepping out of a cubby behind its edge", out_of_cubby, True),
    "kneeling": ("a crouching miner in the middle of the path", kneeling, True),
    "refuge": ("standing in a refuge cubby beside the path: no threat", in_refuge, False),
    "cpra": ("reversing towards an adult standing behind, impact at 50 %", reversing, True),
}

FORWARD_RIG = """rig:
  pose_m: [4.1, 0, 2.0]
"""
# At the rear, facing back (the rig's x axis along the vehicle's -x).
REAR_RIG = """rig:
  pose_m: [-1.8, 0, 2.0]
  rpy_deg: [0, 0, 180]
"""


def scenario(case, medium, v):
    title, geometry, threat = CASES[case]
    x0, t_end, person = geometry(v)
    duration = min(t_end + 2.0, 16.0) if threat else t_end
    media = MEDIA[medium] % {"x": CUBBY_X_M if case in ("cpnco", "refuge") else CROSS_X_M}
    reverse = case == "cpra"
    direction = "direction: reverse, " if reverse else ""
    rig = REAR_RIG if reverse else FORWARD_RIG
    return f"""# Safety suite (docs/safety_suite.md), written by scripts/make_safety_suite.py: edit that.
# {title}; {medium}; vehicle at {v} m/s.
name: {case}_{medium}_v{v}
seed: 11
duration_s: {duration:.2f}
world:
  type: mine_tunnel
  length_m: 80
  width_m: 5.0
  height_m: 4.0
  air_temperature_c: 25
  rock_temperature_c: 26
  support_spacing_m: 12
  lamp_spacing_m: 25
  cubby_spacing_m: 90
  muck_piles: 0
  parked_machines: 0
{media}people:
{person}vehicle: {{type: lhd, start_m: [{x0:.2f}, 0, 0], {direction}speed_mps: {v}, brake_decel_mps2: 3.0, reaction_s: 1.0}}
{rig}  sensors:
    - {{name: tof, model: sr4000, rate_hz: 10, pose_m: [0, 0.07, 0]}}
    - {{name: thermal, model: flir_a300, rate_hz: 10}}
detector:
  pipeline: fusion
  response: intervention
  latency_s: 0.1     # fixed, so the verdicts do not depend on the machine
{THREAT_EXPECT if threat else NO_THREAT_EXPECT}"""


def suite():
    files = {}
    for medium in MEDIA:
        for case in CASES:
            for v in SPEEDS_MPS:
                if case == "cpla" and v <= AHEAD_WALK_MPS:
                    continue  # never closes on the walker
                files[os.path.join(medium, f"{case}_v{v}.yaml")] = scenario(case, medium, v)
    return files


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="fail when assets/tests differs")
    args = parser.parse_args()
    stale = []
    for rel, text in suite().items():
        path = os.path.join(OUT, rel)
        old = open(path).read() if os.path.exists(path) else None
        if old == text:
            continue
        if args.check:
            stale.append(rel)
            continue
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
    if stale:
        sys.exit("make_safety_suite: stale files (rerun the script): " + " ".join(stale))
    print(f"make_safety_suite: {len(suite())} scenarios in {OUT}")


if __name__ == "__main__":
    main()
