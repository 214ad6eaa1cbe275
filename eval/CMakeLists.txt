add_library(tofir_eval
  png_io.cc
)
target_link_libraries(tofir_eval
  PUBLIC tofir_core tofir_scenes tofir_sensor_models tofir_sim tofir_detector
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json tofir_warnings)
