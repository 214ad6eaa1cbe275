# The held-out shifted set of the thermal ROI detector (docs/detector.md "Generalisation"), office
# half; never trained on, and nothing is chosen on it. Against thermal_office.yaml: a cool
# (20.5-21 C) or hot (27.5-29 C) room instead of 21.5-27 C, more desks (6-10 against 3-8), the
# camera low (0.6-0.85 m) or high (2.5-2.8 m, against 0.9-2.4) and tilted 3-6 degrees up or
# 12.5-14.5 down (against 2 up to 12 down), more people sitting, and world seeds 1001-1010
# (training uses 1-20).
#   tofir dataset assets/datasets/thermal_shifted_office.yaml --frames 100 --out out/thermal_shifted_office
base: thermal_office_base.yaml
seed: 1002
world_seeds: {first: 1001, count: 10}
time_s: {uniform: [0, 2]}
world:
  desks: {int_uniform: [6, 10]}
  air_temperature_c: {choice: [20.5, 21, 27.5, 28, 28.5, 29]}
vehicle:
  speed_mps: {uniform: [0, 0.8]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {choice: [0.6, 0.7, 0.85, 2.5, 2.65, 2.8]}
  roll_deg: {uniform: [-3, 3]}
  pitch_deg: {choice: [-6, -5, -4, -3, 12.5, 13.5, 14.5]}
people:
  count: {int_uniform: [2, 5]}
  ahead_m: {uniform: [3.5, 12.5]}
  lateral_m: {uniform: [-3.5, 3.5]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.5, 2.0]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, sitting, bending, arms_raised, crouching],
         weights: [1, 1, 3, 1, 1, 1]}
  clothing: {choice: [office, coat], weights: [1, 1]}
  carrying: none
  hard_hat_probability: 0
