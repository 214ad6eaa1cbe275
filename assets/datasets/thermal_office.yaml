# The office half of the thermal ROI detector's training data (`make models`, with
# thermal_tunnel.yaml): a 15 x 10 m office with 3-8 desks (their PCs and radiators are the warm
# negatives) at 21.5-27 C, seen by one FLIR A300 on an office robot or fixed in the room,
# 0.9-2.4 m above the floor, tilted -2 to 12 degrees down; 2-5 people at 4-12.5 m standing,
# walking, sitting, bending or with raised arms, in office clothes or coats. The held-out
# shifted set that is never trained on: thermal_shifted_office.yaml.
#   tofir dataset assets/datasets/thermal_office.yaml --frames 160 --out out/thermal_office
base: thermal_office_base.yaml
seed: 2
world_seeds: {first: 1, count: 20}
time_s: {uniform: [0, 2]}
world:
  desks: {int_uniform: [3, 8]}
  air_temperature_c: {uniform: [21.5, 27]}
vehicle:
  speed_mps: {uniform: [0, 0.8]}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {uniform: [0.9, 2.4]}
  roll_deg: {uniform: [-2, 2]}
  pitch_deg: {uniform: [-2, 12]}
people:
  count: {int_uniform: [2, 5]}
  ahead_m: {uniform: [4, 12.5]}
  lateral_m: {uniform: [-3.5, 3.5]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {uniform: [1.55, 1.95]}
  speed_mps: {uniform: [0.6, 1.5]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, sitting, bending, arms_raised], weights: [2, 2, 2, 1, 1]}
  clothing: {choice: [office, coat], weights: [3, 1]}
  carrying: none
  hard_hat_probability: 0
