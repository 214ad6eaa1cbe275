add_library(tofir_eval
  calibration_file.cc
  calibration_study.cc
  labels.cc
  png_io.cc
  scenario_session.cc
  sensor_outputs.cc
  previews.cc
)
target_link_libraries(tofir_eval
  PUBLIC tofir_core tofir_scenes tofir_sensor_models tofir_sim tofir_detector
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE ${OpenCV_LIBS} tofir_warnings)
