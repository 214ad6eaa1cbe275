# (becomes a STATIC library with its sources listed here)
add_library(tofir_sensor_models INTERFACE)
target_link_libraries(tofir_sensor_models INTERFACE tofir_core tofir_scenes)
