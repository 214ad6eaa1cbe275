add_executable(tofir
  child_runs.cc
  calibration_commands.cc
  cli_common.cc
  commands.cc
  dataset_commands.cc
  detector_commands.cc
  export_commands.cc
  main.cc
  run_commands.cc
  sweep_commands.cc
  test_commands.cc
)
target_link_libraries(tofir PRIVATE tofir_eval CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
                      tofir_warnings)
