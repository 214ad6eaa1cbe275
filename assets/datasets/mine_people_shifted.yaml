# The shifted evaluation set of the range detector (docs/range_detector.md), never trained on:
# held-out tunnel variants (world seeds 301-302) with what the training spec mine_people.yaml does
# not draw: a cold drift (rock 10-16 C, air 8-14 C against 18-29 / 16-30 C), a rig 2.8-3.2 m high
# pitched 12-18 degrees down on a vehicle (against 0.9-2.6 m, -2 to 12 degrees), more crouching,
# bending and sitting people, mostly coats, and a medium (dust three times in four) in 60 % of
# the frames (against a third, mostly mist).
#   tofir dataset assets/datasets/mine_people_shifted.yaml --frames 120 --out out/range_shifted
base: ../scenarios/mine_default.yaml
seed: 3001
world_seeds: {first: 301, count: 2}
time_s: {uniform: [0, 8]}
world:
  length_m: {uniform: [90, 120]}
  width_m: {uniform: [4.5, 5.5]}
  roughness_m: {uniform: [0.05, 0.12]}
  muck_piles: {int_uniform: [0, 3]}
  rock_temperature_c: {uniform: [10, 16]}
  air_temperature_c: {uniform: [8, 14]}
vehicle:
  speed_mps: {uniform: [0, 4]}
rig:
  mount: vehicle
  height_m: {uniform: [2.8, 3.2]}
  roll_deg: {uniform: [-4, 4]}
  pitch_deg: {uniform: [12, 18]}
people:
  count: {int_uniform: [0, 4]}
  ahead_m: {uniform: [1.5, 25]}
  lateral_m: {uniform: [-2.0, 2.0]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {normal: [1.75, 0.08], min: 1.5, max: 2.0}
  speed_mps: {uniform: [0.8, 1.8]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, crouching, bending, arms_raised, sitting],
         weights: [2, 2, 2, 2, 1, 1]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [1, 1, 3]}
  carrying: {choice: [none, tripod, toolbox], weights: [6, 1, 1]}
  hard_hat_probability: 0.9
media:
  probability: 0.6
  type: {choice: [mist, dust], weights: [1, 3]}
  visibility_m: {log_uniform: [4, 40]}
  local_probability: 0.5
  ahead_m: {uniform: [3, 12]}
  height_m: {uniform: [1, 2.5]}
  radius_m: {uniform: [1, 4]}
