# The detector sees sensor frames and the believed calibration only: it links core, never
# scenes/sim/sensor_models/eval (DESIGN.md "Layers").
add_library(tofir_detector INTERFACE)
target_link_libraries(tofir_detector INTERFACE tofir_core)
