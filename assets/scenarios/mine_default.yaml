# The built-in default scenario (tofir with no scenario argument): an LHD driving down a 120 m
# drift at 3 m/s with a ToF camera, a thermal camera and a Kinect side by side on its front.
# World frame: x along the drift (0 .. length_m), y left, z up, floor at z = 0, drift centred on
# y = 0. Every key is described in docs/scenario.md.
name: mine_default
seed: 1
duration_s: 12

world:
  type: mine_tunnel
  length_m: 120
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
  muck_piles: 2
  parked_machines: 1

people:
  # Crosses the drift in front of the vehicle. The vehicle front (about 4 m ahead of its origin)
  # starts at x = 9 and reaches x = 22 after (22 - 9) / 3 = 4.33 s; walking 2 m at 1.4 m/s takes
  # 1.43 s, so starting at 2.9 s puts the person at y = 0 just as the vehicle arrives.
  - name: crossing
    start_m: [22, -2.0, 0]
    waypoints_m:
      - [22, 2.0, 0]
    speed_mps: 1.4
    start_time_s: 2.9
    pose: walking
    height_m: 1.78
    clothing: overalls
    hard_hat: true
  # Stands at the side further down the drift, facing the vehicle.
  - name: standing
    start_m: [45, 1.3, 0]
    pose: standing
    heading_deg: 180
    height_m: 1.70
    clothing: reflective_vest
    hard_hat: true
  # Walks towards the vehicle carrying a camera tripod in front of the body.
  - name: tripod_carrier
    start_m: [75, -0.9, 0]
    waypoints_m:
      - [30, -0.9, 0]
    speed_mps: 1.2
    pose: walking
    height_m: 1.82
    clothing: overalls
    carrying: tripod
    hard_hat: true

vehicle:
  type: lhd
  start_m: [5, 0, 0]
  heading_deg: 0          # drives towards +x
  speed_mps: 3.0
  brake_decel_mps2: 3.0
  reaction_s: 1.0

rig:
  mount: vehicle
  pose_m: [4.1, 0, 2.0]   # on a bracket at the front of the vehicle, 2 m above the floor
  rpy_deg: [0, 0, 0]      # looking forward (+x of the vehicle)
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
