cmake_minimum_required(VERSION 3.22)
project(tofir VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOFIR_WERROR "Treat warnings as errors (on in CI)" OFF)
option(TOFIR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TOFIR_BUILD_TESTS "Build the tests" ON)
option(TOFIR_FUZZ "Build the libFuzzer harnesses instead of the tests (clang; scripts/fuzz.sh)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings for every tofir target (STYLE.md "Build").
add_library(tofir_warnings INTERFACE)
target_compile_options(tofir_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${TOFIR_WERROR}>:-Werror>)
if(TOFIR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz build (build-fuzz, scripts/fuzz.sh): every library instrumented for libFuzzer's
# coverage and checked by ASan and UBSan (any UBSan report aborts, so the fuzzer sees it); the
# harnesses link libFuzzer's main (fuzz/CMakeLists.txt). Their replay tests are in the normal build.
if(TOFIR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TOFIR_FUZZ=ON needs clang (libFuzzer): CXX=clang++-14 CC=clang-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  set(TOFIR_BUILD_TESTS OFF CACHE BOOL "Build the tests" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED core imgproc imgcodecs calib3d ml videoio)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATHS /usr/include/stb REQUIRED)

# Where the tofir binary finds assets/ when TOFIR_ASSETS is not set.
set(TOFIR_SOURCE_ASSETS "${CMAKE_SOURCE_DIR}/assets")

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(scenes)
add_subdirectory(sensor_models)
add_subdirectory(sim)
add_subdirectory(detector)
add_subdirectory(loop)
add_subdirectory(eval)
add_subdirectory(app)

if(TOFIR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TOFIR_FUZZ OR TOFIR_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
