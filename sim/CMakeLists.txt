add_library(tofir_sim
  mjcf_writer.cc
  mujoco_errors.cc
  offscreen_renderer.cc
)
target_link_libraries(tofir_sim
  PUBLIC tofir_core tofir_scenes mujoco::mujoco
  PRIVATE PkgConfig::OSMESA tofir_warnings)
