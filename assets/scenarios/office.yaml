# An office with desks: two people sitting, one standing, one walking across the room, and an
# office robot carrying a ToF and a thermal camera. The room spans x = 0 .. size_m.x,
# y = -size_m.y / 2 .. size_m.y / 2, floor at z = 0.
name: office
seed: 3
duration_s: 15

world:
  type: office
  size_m: [16, 10, 3]
  desks: 6
  air_temperature_c: 22

people:
  - name: sitting_a
    start_m: [6, 2.5, 0]
    pose: sitting
    heading_deg: -90
    height_m: 1.72
    clothing: office
  - name: sitting_b
    start_m: [10, -2.5, 0]
    pose: sitting
    heading_deg: 90
    height_m: 1.64
    clothing: office
  - name: standing
    start_m: [12, 0.5, 0]
    pose: standing
    heading_deg: 180
    height_m: 1.85
    clothing: coat
  - name: walking
    start_m: [8, -4, 0]
    waypoints_m:
      - [8, 4, 0]
    speed_mps: 1.2
    start_time_s: 2
    height_m: 1.76
    clothing: office

vehicle:
  type: office_robot
  start_m: [1, 0, 0]
  heading_deg: 0
  speed_mps: 0.8
  brake_decel_mps2: 1.5
  reaction_s: 0.5

rig:
  mount: vehicle
  pose_m: [0.3, 0, 1.1]
  sensors:
    - name: tof
      model: sr4000
      rate_hz: 30
      pose_m: [0, 0.04, 0]
    - name: thermal
      model: flir_a300
      rate_hz: 30
      pose_m: [0, -0.04, 0]
