add_library(tofir_sim
  mujoco_errors.cc
)
target_link_libraries(tofir_sim
  PUBLIC tofir_core tofir_scenes mujoco::mujoco
  PRIVATE PkgConfig::OSMESA tofir_warnings)
