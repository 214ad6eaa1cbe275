add_library(tofir_scenes
  calibration_target.cc
  gltf_io.cc
  material.cc
  mesh.cc
  mine_tunnel.cc
  office.cc
  person.cc
  primitives_world.cc
  ray_scene.cc
  scripted_motion.cc
  shapes.cc
  vehicle.cc
  world.cc
  world_builder.cc
)
target_link_libraries(tofir_scenes
  PUBLIC tofir_core embree
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json tofir_warnings)
target_include_directories(tofir_scenes PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
