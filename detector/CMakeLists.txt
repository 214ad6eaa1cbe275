# The detector sees sensor frames and the believed calibration only: it links core (and OpenCV,
# Eigen), never scenes/sim/sensor_models/eval (docs/architecture.md).
add_library(tofir_detector STATIC
  base64_block_check.cc
  detection.cc
  model_storage.cc
  fusion/depth_cloud.cc
  fusion/depth_clusters.cc
  fusion/ground_plane_ranging.cc
  fusion/thermal_depth_fusion.cc
  ego/dead_reckoning.cc
  ego/icp_odometry.cc
  ego/scan_matching.cc
  person_pipeline.cc
  range/flying_pixels.cc
  range/logistic_regression.cc
  range/model_file.cc
  range/prism_classifier.cc
  range/prism_layer.cc
  range/range_detector.cc
  range/scan_segments.cc
  range/segment_classifier.cc
  range/segment_features.cc
  registration/edge_alignment.cc
  registration/extrinsic_refinement.cc
  registration/thermal_edges.cc
  registration/tof_edges.cc
  safety/collision_assessment.cc
  safety/swept_path.cc
  thermal/mlp_classifier.cc
  thermal/parzen_classifier.cc
  thermal/pca_features.cc
  thermal/roi_descriptor.cc
  thermal/svm_classifier.cc
  thermal/template_classifier.cc
  thermal/thermal_classifier.cc
  thermal/thermal_detector.cc
  thermal/thermal_roi.cc
  thermal/thermal_segmentation.cc
  thermal/validation.cc
  tracking/assignment.cc
  tracking/constant_velocity.cc
  tracking/person_tracker.cc
)
# Model files are inflated with zlib within a size limit before OpenCV parses them
# (model_storage.h).
find_package(ZLIB REQUIRED)
target_link_libraries(tofir_detector
  PUBLIC tofir_core ${OpenCV_LIBS}
  PRIVATE ZLIB::ZLIB tofir_warnings)
# Scan matching (ego/scan_matching.h): OpenCV's ICP (libopencv-contrib-dev, which libopencv-dev
# pulls in) and FLANN's k-d tree.
# After the line above: find_package sets OpenCV_LIBS to the components it is asked for.
find_package(OpenCV REQUIRED COMPONENTS surface_matching flann)
target_link_libraries(tofir_detector PRIVATE opencv_surface_matching opencv_flann)
# zlib reads the (gzip-compressed) model files for base64_block_check.cc.
find_package(ZLIB REQUIRED)
target_link_libraries(tofir_detector PRIVATE ZLIB::ZLIB)
# The range detector's logistic regression (range/logistic_regression.h): liblbfgs.
find_library(LBFGS_LIBRARY lbfgs REQUIRED)
target_link_libraries(tofir_detector PRIVATE ${LBFGS_LIBRARY})
