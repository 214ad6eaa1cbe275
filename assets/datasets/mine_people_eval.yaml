# Evaluation data for the person detectors (docs/range_detector.md): the distributions of
# mine_people.yaml in two held-out tunnel variants (world seeds 101-102) that the training set
# never sees, with another frame seed.
#   tofir dataset assets/datasets/mine_people_eval.yaml --frames 120 --out out/range_eval
# The shifted set, never trained on: assets/datasets/mine_people_shifted.yaml.
base: ../scenarios/mine_default.yaml
seed: 1001
world_seeds: {first: 101, count: 2}
time_s: {uniform: [0, 8]}
world:
  length_m: {uniform: [90, 120]}
  width_m: {uniform: [4.5, 5.5]}
  roughness_m: {uniform: [0.05, 0.12]}
  muck_piles: {int_uniform: [0, 3]}
  rock_temperature_c: {uniform: [18, 29]}
  air_temperature_c: {uniform: [16, 30]}
vehicle:
  speed_mps: {uniform: [0, 4]}
rig:
  mount: {choice: [vehicle, world], weights: [3, 1]}
  height_m: {uniform: [0.9, 2.6]}
  roll_deg: {uniform: [-2, 2]}
  pitch_deg: {uniform: [-2, 12]}
people:
  count: {int_uniform: [0, 4]}
  ahead_m: {uniform: [1.5, 25]}
  lateral_m: {uniform: [-2.0, 2.0]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {normal: [1.75, 0.08], min: 1.5, max: 2.0}
  speed_mps: {uniform: [0.8, 1.8]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, crouching, bending, arms_raised, sitting],
         weights: [4, 4, 1, 1, 1, 0.5]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [3, 3, 1]}
  carrying: {choice: [none, tripod, toolbox], weights: [6, 1, 1]}
  hard_hat_probability: 0.9
media:
  probability: 0.33
  type: {choice: [mist, dust], weights: [3, 1]}
  visibility_m: {log_uniform: [5, 60]}
  local_probability: 0.5
  ahead_m: {uniform: [3, 12]}
  height_m: {uniform: [1, 2.5]}
  radius_m: {uniform: [1, 4]}
