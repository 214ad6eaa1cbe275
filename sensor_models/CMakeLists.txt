add_library(tofir_sensor_models STATIC
  ground_truth_camera.cc
  rig.cc
  sensor_preset.cc
  participating_medium.cc
  tof_camera.cc
  tof_bucket_reuse.cc
  tof_frame_renderer.cc
  tof_lamps.cc
  tof_multipath.cc
  tof_outputs.cc
  tof_smooth_rule.cc
  tof_surface_return_table.cc
  planck.cc
  surface_temperature.cc
  thermal_camera.cc
  structured_light_camera.cc
)
target_link_libraries(tofir_sensor_models
  PUBLIC tofir_core tofir_scenes
  PRIVATE TBB::tbb tofir_warnings ${OpenCV_LIBS})
