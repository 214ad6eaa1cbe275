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
