# swap::core - middleware-free basics every process shares: config, logging, clock, geometry, crash-safe files, CRC-32, strict JSON state.
add_library(swap_core config.cpp log.cpp clock.cpp file.cpp json_state.cpp heap.cpp crc32.cpp)
add_library(swap::core ALIAS swap_core)
target_include_directories(swap_core PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_core PUBLIC Eigen3::Eigen spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)

swap_add_unit_test(NAME core_test SOURCES config_test.cpp clock_test.cpp geometry_test.cpp crc32_test.cpp heap_test.cpp LIBS swap::core)
