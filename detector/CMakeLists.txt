# The detector sees sensor frames and the believed calibration only: it links core (and OpenCV,
# Eigen), never scenes/sim/sensor_models/eval (docs/architecture.md).
add_library(tofir_detector STATIC
  thermal/mlp_classifier.cc
  thermal/parzen_classifier.cc
  thermal/pca_features.cc
  thermal/svm_classifier.cc
  thermal/template_classifier.cc
  thermal/thermal_classifier.cc
  thermal/thermal_detector.cc
  thermal/thermal_roi.cc
  thermal/thermal_segmentation.cc
  thermal/validation.cc
)
target_link_libraries(tofir_detector
  PUBLIC tofir_core ${OpenCV_LIBS}
  PRIVATE tofir_warnings)
