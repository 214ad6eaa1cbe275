# The second held-out shifted set of the thermal ROI detector (docs/detector.md
# "Generalisation"), tunnel half. Written and frozen before the box-shape features of model
# version 5 were added, after the first shifted set (thermal_shifted_tunnel.yaml) had been used to
# find why the classifiers failed there; never trained on, and nothing is chosen on it. Against
# thermal_tunnel.yaml: hotter air over colder rock (32.5-35 C over 9-13 C, against 24-32 over
# 16-26.5), the rig low (0.7-1.0 m) or high (2.8-3.4 m, against 1.2-2.6) and tilted 4-7 degrees
# up or 11-15 down (against 2 up to 10 down), dust or mist in 60 % of the frames at 10-35 m
# visibility (against 40-300), wider drifts with closer supports, more people, more of them
# crouching, bending and sitting, and world seeds 2001-2010 (training uses 1-20, the first
# shifted set 1001-1010).
#   tofir dataset assets/datasets/thermal_shifted2_tunnel.yaml --frames 100 --out out/thermal_shifted2_tunnel
base: thermal_tunnel_base.yaml
seed: 2001
world_seeds: {first: 2001, count: 10}
time_s: {uniform: [0, 4]}
world:
  length_m: {uniform: [50, 60]}
  width_m: {uniform: [6.2, 7.5]}
  support_spacing_m: {uniform: [5, 7]}
  muck_piles: {int_uniform: [1, 3]}
  parked_machines: 1
  rock_temperature_c: {uniform: [9, 13]}
  air_temperature_c: {uniform: [32.5, 35]}
vehicle:
  speed_mps: {uniform: [0, 2.5]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {choice: [0.7, 0.8, 0.9, 1.0, 2.8, 3.0, 3.2, 3.4]}
  roll_deg: {uniform: [-3.5, 3.5]}
  pitch_deg: {choice: [-7, -6, -5, -4, 11, 12, 13, 14, 15]}
people:
  count: {int_uniform: [3, 6]}
  ahead_m: {uniform: [4, 20]}
  lateral_m: {uniform: [-2.5, 2.5]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.45, 2.05]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, crouching, bending, arms_raised, sitting],
         weights: [1, 1, 2, 2, 1, 2]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [1, 2, 1]}
  carrying: {choice: [none, tripod, toolbox], weights: [2, 1, 1]}
  hard_hat_probability: 0.5
media:
  probability: 0.6
  type: {choice: [mist, dust], weights: [1, 1]}
  visibility_m: {log_uniform: [10, 35]}
  local_probability: 0.6
  ahead_m: {uniform: [3, 15]}
  height_m: {uniform: [1, 2.5]}
  radius_m: {uniform: [1, 4]}
