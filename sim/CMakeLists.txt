add_library(tofir_sim
  mjcf_writer.cc
  mujoco_errors.cc
  odometry.cc
  offscreen_renderer.cc
  pose_track.cc
  previews.cc
  proximity.cc
  sim_model.cc
  simulator.cc
  timeline.cc
  vehicle_controller.cc
)
target_link_libraries(tofir_sim
  PUBLIC tofir_core tofir_scenes mujoco::mujoco
  PRIVATE PkgConfig::OSMESA tofir_warnings)
