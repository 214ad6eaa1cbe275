# One test binary per layer (tests/ mirrors the source folders).
add_library(tofir_test_util STATIC test_util.cc)
target_compile_definitions(tofir_test_util PUBLIC TOFIR_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")

function(tofir_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} tofir_test_util GTest::gtest_main
                        tofir_warnings)
  target_compile_definitions(${name} PRIVATE
    TOFIR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TOFIR_PYTHON="/usr/bin/python3")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                       "TOFIR_ASSETS=${CMAKE_SOURCE_DIR}/assets")
endfunction()

tofir_add_tests(tofir_core_tests
  SOURCES
    core/camera_model_test.cc
    core/config_reader_test.cc
    core/rng_test.cc
    core/scenario_test.cc
  LIBS tofir_core ${OpenCV_LIBS})

# Repository checks: formatting (clang-format) and the layer rules of DESIGN.md.
add_test(NAME format_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format.sh)
add_test(NAME layer_check COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh)

tofir_add_tests(tofir_eval_tests
  SOURCES
    eval/calibration_file_test.cc
    eval/labels_test.cc
  LIBS tofir_eval ${OpenCV_LIBS})
