# Training data for the thermal ROI detector's default models (`make models`, docs/detector.md):
# short deep-mine drifts seen by one FLIR A300, randomised in what real sites differ in. The rig
# sits on an LHD's front or stands fixed in the drift, 1.2-2.6 m above the floor, tilted -2 to
# 10 degrees down and rolled up to 2 degrees; dry-bulb air 24-32 C over rock held at 16-26.5 C by
# ventilation (the paper's site, 27-31 C over 20-26.5 C, lies inside); 2-5 people at 4-24 m in
# every pose and clothing, carrying tripods or toolboxes; a third of the frames with mist or dust
# (visibility 40-300 m, homogeneous or a local cloud); the drift's own warm objects (lamps,
# parked machines) as the negatives. 20 world seeds; `tofir train` holds whole world seeds out.
# The office half of the data: thermal_office.yaml. The held-out shifted set that is never
# trained on: thermal_shifted_tunnel.yaml.
#   tofir dataset assets/datasets/thermal_tunnel.yaml --frames 160 --out out/thermal_tunnel
base: thermal_tunnel_base.yaml
seed: 1
world_seeds: {first: 1, count: 20}
time_s: {uniform: [0, 4]}
world:
  width_m: {uniform: [4.5, 6]}
  support_spacing_m: {uniform: [8, 15]}
  muck_piles: {int_uniform: [0, 2]}
  parked_machines: {int_uniform: [0, 1]}
  rock_temperature_c: {uniform: [16, 26.5]}
  air_temperature_c: {uniform: [24, 32]}
vehicle:
  speed_mps: {uniform: [0, 2]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {uniform: [1.2, 2.6]}
  roll_deg: {uniform: [-2, 2]}
  pitch_deg: {uniform: [-2, 10]}
people:
  count: {int_uniform: [2, 5]}
  ahead_m: {uniform: [4, 24]}
  lateral_m: {uniform: [-1.6, 1.6]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.55, 1.95]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, crouching, bending, arms_raised, sitting],
         weights: [3, 3, 1, 1, 1, 1]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [2, 1, 1]}
  carrying: {choice: [none, tripod, toolbox], weights: [6, 1, 1]}
  hard_hat_probability: 0.7
media:
  probability: 0.33
  type: {choice: [mist, dust]}
  visibility_m: {log_uniform: [40, 300]}
  local_probability: 0.5
  ahead_m: {uniform: [3, 15]}
  height_m: {uniform: [1, 2.5]}
  radius_m: {uniform: [1, 4]}
