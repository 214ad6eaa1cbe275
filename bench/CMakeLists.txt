# Benchmarks (Google Benchmark; run with --benchmark_format=json for JSON output).
add_executable(tofir_bench
  ray_bench.cc
)
target_link_libraries(tofir_bench PRIVATE tofir_sensor_models tofir_scenes tofir_core
                      benchmark::benchmark tofir_warnings)

# Sensor pipeline benchmarks (ToF, thermal) against bare Embree on the same rays.
add_executable(tofir_sensor_bench
  sensor_bench.cc
)
target_link_libraries(tofir_sensor_bench PRIVATE tofir_sensor_models tofir_scenes tofir_core
                      benchmark::benchmark tofir_warnings)

# Thermal ROI detector: PCA + MLP against OpenCV, frames/s of segmentation + classification.
add_executable(tofir_detector_bench
  detector_bench.cc
)
find_package(OpenCV REQUIRED COMPONENTS objdetect)  # HOG people detector, the baseline
target_link_libraries(tofir_detector_bench PRIVATE tofir_detector opencv_objdetect
                      benchmark::benchmark tofir_warnings)

# MuJoCo simulation steps/s on the default scenario (issue 5).
add_executable(tofir_sim_bench
  sim_bench.cc
)
target_link_libraries(tofir_sim_bench PRIVATE tofir_sim tofir_scenes tofir_core
                      benchmark::benchmark tofir_warnings)

# Dataset frames/s with the time split per stage, and ground-truth rays/s (issue 6).
add_executable(tofir_dataset_bench
  dataset_bench.cc
)
target_link_libraries(tofir_dataset_bench PRIVATE tofir_eval tofir_sensor_models tofir_scenes
                      tofir_core opencv_imgcodecs opencv_imgproc opencv_core
                      benchmark::benchmark tofir_warnings)
