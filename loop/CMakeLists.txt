# The closed loop (docs/closed_loop.md): the detector's pipeline, tracker and collision
# assessment driven by sensor frames and odometry, and the vehicle's responses. Above detector
# and sim; eval runs it and scores its outcome.
add_library(tofir_loop STATIC
  closed_loop.cc
  intervention_controller.cc
  loop_config.cc
  step_json.cc
)
target_link_libraries(tofir_loop
  PUBLIC tofir_core tofir_detector tofir_sim nlohmann_json::nlohmann_json
  PRIVATE tofir_warnings)
