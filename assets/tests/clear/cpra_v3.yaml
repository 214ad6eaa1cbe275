# Safety suite (docs/safety_suite.md), written by scripts/make_safety_suite.py: edit that.
# reversing towards an adult standing behind, impact at 50 %; clear; vehicle at 3 m/s.
name: cpra_clear_v3
seed: 11
duration_s: 8.33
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
people:
  - {name: behind, start_m: [35.0, 0.00, 0], heading_deg: 180, clothing: overalls, hard_hat: true}
vehicle: {type: lhd, start_m: [55.80, 0, 0], direction: reverse, speed_mps: 3, brake_decel_mps2: 3.0, reaction_s: 1.0}
rig:
  pose_m: [-1.8, 0, 2.0]
  rpy_deg: [0, 0, 180]
  sensors:
    - {name: tof, model: sr4000, rate_hz: 10, pose_m: [0, 0.07, 0]}
    - {name: thermal, model: flir_a300, rate_hz: 10}
detector:
  pipeline: fusion
  response: intervention
  latency_s: 0.1     # fixed, so the verdicts do not depend on the machine
expect:
  collision: {equals: false}
  impact_speed_mps: {max: 0, acceptable: 2.78}   # Euro NCAP's lowest band: < 10 km/h
  braked: {equals: true}
  ttc_at_warning_s: {min: 1.7}                   # Euro NCAP: warning at TTC >= 1.7 s
  warning_before_intervention: {equals: true}    # MSHA 30 CFR 75.1732: warn, then stop
  false_alerts: {max: 0, optional: true}
