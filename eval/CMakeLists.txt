add_library(tofir_eval
  dataset/calibration_file.cc
  dataset/coco_export.cc
  dataset/dataset_manifest.cc
  dataset/dataset_spec.cc
  dataset/dataset_writer.cc
  dataset/labels.cc
  dataset/sensor_outputs.cc
  metrics/loop_metrics.cc
  metrics/roc.cc
  metrics/roi_labels.cc
  report/contact_sheet.cc
  report/previews.cc
  report/report_html.cc
  run/loop_driver.cc
  run/scenario_run.cc
  run/scenario_session.cc
  studies/calibration_study.cc
  studies/thermal_data.cc
  studies/thermal_eval.cc
  studies/thermal_scenes.cc
  studies/thermal_training.cc
  testing/expectation.cc
  testing/run_metrics.cc
  testing/test_report.cc
)
target_link_libraries(tofir_eval
  PUBLIC tofir_core tofir_io tofir_scenes tofir_sensor_models tofir_sim tofir_detector tofir_loop
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE ${OpenCV_LIBS} tofir_warnings)
