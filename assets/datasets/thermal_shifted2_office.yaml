# The second held-out shifted set of the thermal ROI detector (docs/detector.md
# "Generalisation"), office half; written and frozen with thermal_shifted2_tunnel.yaml (see there),
# never trained on, and nothing is chosen on it. Against thermal_office.yaml: a cool (20-20.5 C)
# or hot (29-30 C) room instead of 21.5-27 C, more desks (7-10 against 3-8), the camera low
# (0.55-0.75 m) or high (2.6-2.9 m, against 0.9-2.4) and tilted 4-7 degrees up or 13-15 down
# (against 2 up to 12 down), more people, more of them sitting and crouching, and world seeds
# 2001-2010.
#   tofir dataset assets/datasets/thermal_shifted2_office.yaml --frames 100 --out out/thermal_shifted2_office
base: thermal_office_base.yaml
seed: 2002
world_seeds: {first: 2001, count: 10}
time_s: {uniform: [0, 2]}
world:
  desks: {int_uniform: [7, 10]}
  air_temperature_c: {choice: [20, 20.5, 29, 29.5, 30]}
vehicle:
  speed_mps: {uniform: [0, 0.8]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {choice: [0.55, 0.65, 0.75, 2.6, 2.75, 2.9]}
  roll_deg: {uniform: [-3.5, 3.5]}
  pitch_deg: {choice: [-7, -6, -5, -4, 13, 14, 15]}
people:
  count: {int_uniform: [2, 6]}
  ahead_m: {uniform: [3, 12]}
  lateral_m: {uniform: [-3.8, 3.8]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.45, 2.05]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, sitting, bending, arms_raised, crouching],
         weights: [1, 1, 2, 1, 1, 2]}
  clothing: {choice: [office, coat], weights: [1, 1]}
  carrying: none
  hard_hat_probability: 0
