# The base scenario of the thermal ROI detector's office specs (thermal_office.yaml for
# training, thermal_shifted_office.yaml held out): a 15 x 10 m office and an office robot carrying
# one FLIR A300. The specs draw everything else.
name: thermal_office
seed: 2
duration_s: 20
world:
  type: office
  size_m: [15, 10, 3]
  desks: 5
  air_temperature_c: 24
vehicle:
  type: office_robot
  start_m: [0.2, 0, 0]
  heading_deg: 0
  speed_mps: 0.5
rig:
  mount: vehicle
  pose_m: [0.3, 0, 1.2]
  rpy_deg: [0, 4, 0]
  sensors:
    - name: thermal
      model: flir_a300
