# libFuzzer harnesses, one per input reader (docs/testing.md "Fuzzing"). With -DTOFIR_FUZZ=ON
# (clang, build-fuzz, scripts/fuzz.sh) each becomes a fuzzer fuzz_<harness>; in the normal build
# each becomes a replay test fuzz_replay_<harness> that feeds the harness its seeds
# (fuzz/seeds.txt) and regression inputs (tests/data/fuzz/<harness>/) once each.
add_library(tofir_fuzz_input STATIC fuzz_input.cc)
target_link_libraries(tofir_fuzz_input PRIVATE tofir_warnings)

if(TOFIR_FUZZ)
  add_custom_target(fuzz_all)
endif()

# The seed paths of `harness` in fuzz/seeds.txt, globs expanded.
function(tofir_fuzz_seeds harness out)
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/seeds.txt lines REGEX "^${harness}( |$)")
  separate_arguments(words UNIX_COMMAND "${lines}")
  list(POP_FRONT words)
  set(paths)
  foreach(pattern IN LISTS words)
    file(GLOB matched ${CMAKE_SOURCE_DIR}/${pattern})
    if(NOT matched)
      message(FATAL_ERROR "fuzz/seeds.txt: ${harness}: nothing matches ${pattern}")
    endif()
    list(APPEND paths ${matched})
  endforeach()
  set(${out} ${paths} PARENT_SCOPE)
endfunction()

function(tofir_add_fuzz_harness harness)
  set(libs ${ARGN} tofir_fuzz_input tofir_warnings)
  if(TOFIR_FUZZ)
    add_executable(fuzz_${harness} ${harness}_fuzz.cc)
    target_link_libraries(fuzz_${harness} PRIVATE ${libs})
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${harness})
  else()
    add_executable(fuzz_replay_${harness} ${harness}_fuzz.cc replay_main.cc)
    target_link_libraries(fuzz_replay_${harness} PRIVATE ${libs})
    tofir_fuzz_seeds(${harness} seeds)
    file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/data/fuzz/${harness}/*)
    add_test(NAME fuzz_replay_${harness} COMMAND fuzz_replay_${harness} ${seeds} ${regressions})
    set_tests_properties(fuzz_replay_${harness} PROPERTIES
                         ENVIRONMENT "TOFIR_ASSETS=${CMAKE_SOURCE_DIR}/assets")
  endif()
endfunction()

tofir_add_fuzz_harness(scenario tofir_eval)
tofir_add_fuzz_harness(dataset_spec tofir_eval)
tofir_add_fuzz_harness(sensor_preset tofir_sensor_models)
tofir_add_fuzz_harness(materials tofir_scenes)
tofir_add_fuzz_harness(gltf tofir_scenes)
tofir_add_fuzz_harness(png tofir_io ${OpenCV_LIBS})
tofir_add_fuzz_harness(model tofir_detector ${OpenCV_LIBS})
tofir_add_fuzz_harness(dataset_manifest tofir_eval)
tofir_add_fuzz_harness(dataset_resume tofir_eval)
