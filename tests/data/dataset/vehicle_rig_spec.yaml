# A dataset spec over vehicle.yaml for the MCAP export test (tests/eval/mcap_export_test.py):
# the rig drawn on the vehicle or fixed in the world where the vehicle carries it, at a drawn
# height, roll, pitch and yaw in every frame, at a drawn time along the vehicle's drive.
base: vehicle.yaml
seed: 7
time_s: {uniform: [0, 0.8]}
people: {count: 0}
rig:
  mount: {choice: [vehicle, world]}
  height_m: {uniform: [1.2, 1.8]}
  roll_deg: {uniform: [-3, 3]}
  pitch_deg: {uniform: [0, 10]}
  yaw_deg: {uniform: [-6, 6]}
