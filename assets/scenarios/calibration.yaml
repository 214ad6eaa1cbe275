# Rig calibration study (docs/calibration.md): a world-mounted rig with the SR4000 ToF camera and
# the FLIR A300 thermal camera a few centimetres apart, looking along +x at a far wall. The
# checkerboard target is added by `tofir calibrate` (eval/studies/calibration_study.h) in many poses
# between 0.8 and 2.5 m; the wall at 6 m only gives both cameras a quiet background (a dim ToF
# return, and air temperature in LWIR).
name: calibration
seed: 7
duration_s: 1

world:
  type: primitives
  air_temperature_c: 20
  objects:
    - name: back_wall
      shape: box
      size_m: [0.1, 12, 8]
      pose_m: [6.05, 0, 1.2]
      material: concrete
      reflectance_nir: 0.3
      emissivity: 0.95
      temperature_c: 20

rig:
  mount: world
  pose_m: [0, 0, 1.2]
  rpy_deg: [0, 0, 0]
  sensors:
    - name: tof
      model: sr4000
      rate_hz: 30
      # 0.5 ms instead of the default 3 ms: white paper at 1.1-1.8 m saturates the pixels at
      # 3 ms, and clipped squares shift the detected corners by up to 0.35 px.
      integration_time_s: 0.0005
    # 6 cm to the right (-y), 2 cm up, slightly toed in and rolled: every component of the
    # ToF-to-thermal extrinsics is non-zero.
    - name: thermal
      model: flir_a300
      rate_hz: 30
      pose_m: [0.01, -0.06, 0.02]
      rpy_deg: [0.5, -1.0, 1.5]
