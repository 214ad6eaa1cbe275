# The base scenario of the thermal ROI detector's tunnel specs (thermal_tunnel.yaml for
# training, thermal_shifted_tunnel.yaml held out): a 50 m drift and an LHD carrying one FLIR A300 on
# its front. The specs draw everything else.
name: thermal_tunnel
seed: 1
duration_s: 20
world:
  type: mine_tunnel
  length_m: 50
  width_m: 5
  height_m: 4
  mesh_resolution_m: 0.12
  rock_temperature_c: 24
  air_temperature_c: 29
  support_spacing_m: 12
  lamp_spacing_m: 12
  cubby_spacing_m: 0
  muck_piles: 1
  parked_machines: 0
vehicle:
  type: lhd
  start_m: [-3, 0, 0]
  heading_deg: 0
  speed_mps: 1
rig:
  mount: vehicle
  pose_m: [4.1, 0, 1.8]
  rpy_deg: [0, 4, 0]
  sensors:
    - name: thermal
      model: flir_a300
