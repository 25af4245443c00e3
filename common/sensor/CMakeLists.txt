# swap::sensor - the robot's range sensor model (config/sensor.yaml, presets in config/sensors/),
# shared by swap_sim, swap_mapping and swap_planner.
add_library(swap_sensor range_sensor.cpp)
add_library(swap::sensor ALIAS swap_sensor)
target_include_directories(swap_sensor PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_sensor PUBLIC swap::core)

swap_add_unit_test(NAME sensor_test SOURCES range_sensor_test.cpp LIBS swap::sensor)
