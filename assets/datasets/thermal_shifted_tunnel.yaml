# The held-out shifted set of the thermal ROI detector (docs/detector.md "Generalisation"), tunnel
# half; never trained on, and nothing is chosen on it. Everything thermal_tunnel.yaml randomises,
# shifted outside its ranges: hotter air over colder rock (air 32-34 C over rock 12-16 C, against
# 24-32 over 16-26.5; colder air puts the clothing below the segmentation window,
# docs/detector.md), the rig mounted low (0.8-1.1 m) or high (2.7-3.2 m, against 1.2-2.6) and
# tilted 3-6 degrees up or 10.5-13.5 down (against 2 up to 10 down), dust or mist (mostly local
# clouds) in half the frames at 15-40 m visibility (against 40-300), wider drifts with closer
# supports, more people crouching, bending and sitting, and world seeds 1001-1010 (training uses
# 1-20).
#   tofir dataset assets/datasets/thermal_shifted_tunnel.yaml --frames 100 --out out/thermal_shifted_tunnel
#   tofir eval-thermal --data out/thermal_shifted_tunnel --data out/thermal_shifted_office \
#     --models assets/models --out out/thermal_shifted_report --all-frames --stress-frames 0
base: thermal_tunnel_base.yaml
seed: 1001
world_seeds: {first: 1001, count: 10}
time_s: {uniform: [0, 4]}
world:
  length_m: {uniform: [50, 60]}
  width_m: {uniform: [6, 7]}
  support_spacing_m: {uniform: [6, 8]}
  muck_piles: {int_uniform: [1, 3]}
  parked_machines: 1
  rock_temperature_c: {uniform: [12, 16]}
  air_temperature_c: {uniform: [32, 34]}
vehicle:
  speed_mps: {uniform: [0, 2]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {choice: [0.8, 0.9, 1.0, 1.1, 2.7, 2.85, 3.0, 3.2]}
  roll_deg: {uniform: [-3, 3]}
  pitch_deg: {choice: [-6, -5, -4, -3, 10.5, 11.5, 12.5, 13.5]}
people:
  count: {int_uniform: [2, 5]}
  ahead_m: {uniform: [4, 22]}
  lateral_m: {uniform: [-2.2, 2.2]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.5, 2.0]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, crouching, bending, arms_raised, sitting],
         weights: [1, 1, 1, 1, 1, 1]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [1, 1, 1]}
  carrying: {choice: [none, tripod, toolbox], weights: [2, 1, 1]}
  hard_hat_probability: 0.9
media:
  probability: 0.5
  type: {choice: [mist, dust], weights: [1, 2]}
  visibility_m: {log_uniform: [15, 40]}
  local_probability: 0.7
  ahead_m: {uniform: [3, 15]}
  height_m: {uniform: [1, 2.5]}
  radius_m: {uniform: [1, 4]}
