# Benchmarks: one swap_bench_NAME per hot path, each printing one JSON object on stdout
# (`tools/swap bench NAME`). Never CTest tests. All build from one support library: statistics,
# timing, command lines (CLI11), JSON output (nlohmann_json) and the simulator's lidar as a scan
# source, so no service folder holds a benchmark or includes another service's headers.
add_library(swap_bench_support STATIC bench_support.cpp)
target_include_directories(swap_bench_support PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(swap_bench_support PUBLIC swap::core swap::sim_core swap::mapping_synthetic
  CLI11::CLI11 nlohmann_json::nlohmann_json)

swap_add_bench(NAME dds SOURCES dds_bench.cpp LIBS swap_bench_support swap::dds)
swap_add_bench(NAME lidar SOURCES lidar_bench.cpp LIBS swap_bench_support)
swap_add_bench(NAME mapping SOURCES mapping_bench.cpp LIBS swap_bench_support swap::block_pool)
find_package(ZLIB REQUIRED)  # the journal checksum's stock reference
swap_add_bench(NAME meshing SOURCES meshing_bench.cpp LIBS swap_bench_support swap::meshing_core swap::core ZLIB::ZLIB)
swap_add_bench(NAME tsp SOURCES tsp_bench.cpp LIBS swap_bench_support swap::tsp)
swap_add_bench(NAME exploration SOURCES exploration_bench.cpp LIBS swap_bench_support swap::planner_core fcl)
swap_add_bench(NAME inspection SOURCES inspection_bench.cpp LIBS swap_bench_support swap::planner_core fcl)
swap_add_bench(NAME mcap SOURCES mcap_bench.cpp LIBS swap_bench_support swap::mcap)
