add_library(tofir_scenes
  mesh.cc
)
target_link_libraries(tofir_scenes
  PUBLIC tofir_core embree
  PRIVATE TBB::tbb tofir_warnings)
target_include_directories(tofir_scenes PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
