# Evaluation data for claim (d) of the range detector (docs/range_detector.md "3D detection"):
# clear air, a rig of the ToF camera, the thermal camera and the Kinect on a post 1.1 m above the
# floor of a mine drift (the view then holds a whole person from about 2.8 m to the ToF camera's
# 5 m unambiguous range and the Kinect's 4 m), and 1-4 people 2.8-7 m ahead standing, walking or
# sitting, some with a survey tripod, some behind others: `tofir eval-detector` splits them into
# the categories easy, tripod, sitting and occluded. Held-out worlds (seeds 201-203) that no
# training spec uses.
#   tofir dataset assets/datasets/mine_people_categories.yaml --frames 240 --out out/categories
base:
  name: mine_people_categories
  seed: 1
  duration_s: 10
  world:
    type: mine_tunnel
    length_m: 60
    width_m: 5.0
    height_m: 4.0
    roughness_m: 0.08
    mesh_resolution_m: 0.05
    air_temperature_c: 25
    rock_temperature_c: 26
    support_spacing_m: 12
    support_type: steel
    lamp_spacing_m: 25
    cubby_spacing_m: 40
    duct: true
    rails: false
    muck_piles: 1
    parked_machines: 0
  rig:
    mount: world
    pose_m: [8, 0, 1.1]
    rpy_deg: [0, 0, 0]
    sensors:
      - name: tof
        model: sr4000
        rate_hz: 30
        pose_m: [0, 0.07, 0]
      - name: thermal
        model: flir_a300
        rate_hz: 30
        pose_m: [0, 0, 0]
      - name: kinect
        model: kinect_v1
        rate_hz: 30
        pose_m: [0, -0.07, 0]
seed: 2001
world_seeds: {first: 201, count: 3}
world:
  width_m: {uniform: [4.5, 5.5]}
  roughness_m: {uniform: [0.05, 0.12]}
  muck_piles: {int_uniform: [0, 2]}
  rock_temperature_c: {choice: [26, 27.5, 29]}
  air_temperature_c: {uniform: [22, 28]}
people:
  count: {int_uniform: [1, 4]}
  ahead_m: {uniform: [2.8, 7]}
  lateral_m: {uniform: [-1.5, 1.5]}
  heading_deg: {uniform: [-180, 180]}
  height_m: {normal: [1.75, 0.08], min: 1.5, max: 2.0}
  speed_mps: {uniform: [0.8, 1.8]}
  gait_time_s: {uniform: [0, 2]}
  pose: {choice: [standing, walking, sitting], weights: [3, 3, 2]}
  clothing: {choice: [overalls, reflective_vest, coat], weights: [3, 3, 1]}
  carrying: {choice: [none, tripod], weights: [2, 1]}
  hard_hat_probability: 0.9
