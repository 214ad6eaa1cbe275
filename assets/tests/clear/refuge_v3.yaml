# Safety suite (docs/safety_suite.md), written by scripts/make_safety_suite.py: edit that.
# standing in a refuge cubby beside the path: no threat; clear; vehicle at 3 m/s.
name: refuge_clear_v3
seed: 11
duration_s: 7.00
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
  - {name: sheltered, start_m: [45.0, 3.6, 0], heading_deg: -90, clothing: reflective_vest, hard_hat: true}
vehicle: {type: lhd, start_m: [21.90, 0, 0], speed_mps: 3, brake_decel_mps2: 3.0, reaction_s: 1.0}
rig:
  pose_m: [4.1, 0, 2.0]
  sensors:
    - {name: tof, model: sr4000, rate_hz: 10, pose_m: [0, 0.07, 0]}
    - {name: thermal, model: flir_a300, rate_hz: 10}
detector:
  pipeline: fusion
  response: intervention
  latency_s: 0.1     # fixed, so the verdicts do not depend on the machine
expect:
  collision: {equals: false}
  interventions: {equals: 0}                     # nobody in the path: no stop allowed
  false_alerts: {equals: 0}
