# swap::core - middleware-free basics every process shares: config, logging, clock, geometry, crash-safe files, CRC-32, strict JSON state.
add_library(swap_core config.cpp params.cpp world_bounds.cpp log.cpp clock.cpp file.cpp json_state.cpp heap.cpp crc32.cpp)
add_library(swap::core ALIAS swap_core)
target_include_directories(swap_core PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_core PUBLIC Eigen3::Eigen spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)

# Global operator new / delete serving small blocks from a pool (block_pool.hpp): linked only into
# the programs that hold OctoMap trees, and it serves nothing until they call enableBlockPool().
add_library(swap_block_pool block_pool.cpp)
add_library(swap::block_pool ALIAS swap_block_pool)
target_include_directories(swap_block_pool PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_block_pool PUBLIC swap::core)

swap_add_unit_test(NAME core_test SOURCES config_test.cpp params_test.cpp clock_test.cpp geometry_test.cpp crc32_test.cpp heap_test.cpp LIBS swap::core)
swap_add_unit_test(NAME core_block_pool_test SOURCES block_pool_test.cpp LIBS swap::block_pool)
