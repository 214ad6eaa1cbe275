# Analytic scene: a flat wall whose front face is at exactly x = 2.000 m, facing a ToF camera at
# the origin that looks along +x. Every pixel's z-depth is 2.000 m; the radial distance of a
# pixel with normalised image coordinates (u, v) is 2.000 * sqrt(1 + u^2 + v^2) m.
name: wall_2m
seed: 1
duration_s: 1

world:
  type: primitives
  air_temperature_c: 20
  objects:
    # A 0.1 m thick box centred at x = 2.05: its front face is the plane x = 2.000. It is
    # 8 m x 8 m, far larger than the SR4000 footprint at 2 m (about 1.6 m x 1.25 m).
    - name: wall
      shape: box
      size_m: [0.1, 8, 8]
      pose_m: [2.05, 0, 1.0]
      material: concrete
      reflectance_nir: 0.5
      emissivity: 0.92
      temperature_c: 20

rig:
  mount: world
  pose_m: [0, 0, 1.0]
  rpy_deg: [0, 0, 0]
  sensors:
    - name: tof
      model: sr4000
      rate_hz: 30
