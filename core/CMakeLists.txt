add_library(tofir_core
  calibration.cc
  camera_model.cc
  config_reader.cc
  config_schema.cc
  error.cc
  input_file.cc
  limits.cc
  markup.cc
  math.cc
  message_text.cc
  paths.cc
  progress.cc
  rng.cc
  scenario.cc
  threading.cc
  yaml_shape.cc
)
target_link_libraries(tofir_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp TBB::tbb tofir_warnings)
target_compile_definitions(tofir_core PRIVATE
  TOFIR_SOURCE_ASSETS="${TOFIR_SOURCE_ASSETS}" TOFIR_VERSION="${PROJECT_VERSION}")
