# small.yaml's floor, wall and people with a utility vehicle driving towards the wall and the rig
# on its front (tests/eval/run/scenario_session_test.cc, tests/eval/mcap_export_test.py: the
# vehicle's pose in labels.json and the /tf chain world -> base_link -> rig).
name: dataset_vehicle
seed: 3
duration_s: 1

world:
  type: primitives
  air_temperature_c: 22
  objects:
    - name: floor
      shape: box
      size_m: [16, 8, 0.1]
      pose_m: [3, 0, -0.05]
      material: concrete
      temperature_c: 22
    - name: back_wall
      shape: box
      size_m: [0.1, 8, 4]
      pose_m: [6.05, 0, 2]
      material: concrete
      temperature_c: 24

people:
  - name: stander
    start_m: [4.5, 0.8, 0]
    pose: standing
    heading_deg: 180
    clothing: reflective_vest

vehicle:
  type: utility
  start_m: [-3, 0.2, 0]
  heading_deg: 4
  speed_mps: 1.5

rig:
  mount: vehicle
  pose_m: [1.6, 0.1, 1.5]
  rpy_deg: [1, 5, -2]
  sensors:
    - name: tof
      model: sr4000
      rate_hz: 30
      pose_m: [0, 0.07, 0]
    - name: thermal
      model: flir_a300
      rate_hz: 30
    - name: kinect
      model: kinect_v1
      rate_hz: 30
      pose_m: [0, -0.07, 0]
