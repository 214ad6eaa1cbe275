add_library(tofir_scenes
  actors/person.cc
  actors/scripted_motion.cc
  actors/vehicle.cc
  generators/calibration_target.cc
  generators/mine_tunnel.cc
  generators/office.cc
  generators/primitives_world.cc
  gltf/gltf_export.cc
  gltf/gltf_import.cc
  gltf/gltf_import_checks.cc
  gltf/gltf_schema.cc
  world/material.cc
  world/mesh.cc
  world/ray_scene.cc
  world/shapes.cc
  world/world.cc
  world/world_builder.cc
)
target_link_libraries(tofir_scenes
  PUBLIC tofir_core embree
  PRIVATE tofir_io TBB::tbb nlohmann_json::nlohmann_json tofir_warnings)
target_include_directories(tofir_scenes PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
