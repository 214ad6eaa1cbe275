# A dataset spec over small.yaml for the rig test (tests/eval/dataset_test.py, case rig): the
# world-mounted rig at a drawn height, roll, pitch and yaw in every frame, nobody in view.
base: small.yaml
seed: 5
people: {count: 0}
rig:
  height_m: {uniform: [0.8, 2.4]}
  roll_deg: {uniform: [-4, 4]}
  pitch_deg: {uniform: [15, 25]}     # down: the floor and the back wall in view
  yaw_deg: {uniform: [-8, 8]}
