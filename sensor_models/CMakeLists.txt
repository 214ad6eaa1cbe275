add_library(tofir_sensor_models STATIC
  camera/ray_tables.cc
  ground_truth/ground_truth_camera.cc
  media/participating_medium.cc
  rig/rig.cc
  rig/sensor_preset.cc
  sensor.cc
  structured_light/structured_light_camera.cc
  structured_light/structured_light_film.cc
  structured_light/structured_light_lateral_pixels.cc
  structured_light/structured_light_lateral_rays.cc
  structured_light/structured_light_rays.cc
  structured_light/structured_light_response.cc
  structured_light/structured_light_shadow.cc
  thermal/footprint_sampler.cc
  thermal/pixel_classifier.cc
  thermal/planck.cc
  thermal/surface_temperature.cc
  thermal/thermal_camera.cc
  thermal/thermal_film.cc
  thermal/thermal_images.cc
  thermal/thermal_response.cc
  tof/tof_adaptive_sampler.cc
  tof/tof_bucket_light.cc
  tof/tof_bucket_poses.cc
  tof/tof_bucket_reuse.cc
  tof/tof_camera.cc
  tof/tof_film.cc
  tof/tof_frame_renderer.cc
  tof/tof_lamps.cc
  tof/tof_multipath.cc
  tof/tof_outputs.cc
  tof/tof_smooth_rule.cc
  tof/tof_surface_return_table.cc
)
target_link_libraries(tofir_sensor_models
  PUBLIC tofir_core tofir_scenes
  PRIVATE TBB::tbb tofir_warnings ${OpenCV_LIBS})
