# One person standing 4 m ahead of the rig with its centre on the right border of the thermal
# camera's image (25 deg wide): the border cuts it, while the Kinect (57 deg) sees all of it.
# tests/eval/dataset_test.py checks visible_fraction against the Kinect's silhouette.
name: truncated
seed: 5
duration_s: 1

world:
  type: primitives
  air_temperature_c: 22
  objects:
    - name: floor
      shape: box
      size_m: [12, 8, 0.1]
      pose_m: [5, 0, -0.05]
      material: concrete
      temperature_c: 22

people:
  - name: cut
    start_m: [4, -0.886, 0]
    pose: standing
    heading_deg: 180
    clothing: overalls

rig:
  mount: world
  pose_m: [0, 0, 1.2]
  sensors:
    - name: thermal
      model: flir_a300
      rate_hz: 30
    - name: kinect
      model: kinect_v1
      rate_hz: 30
