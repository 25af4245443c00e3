# Planner benchmarks (not tests): maps from the simulator's lidar in the default world, integrated
# by the mapping core. Included from CMakeLists.txt; run with `tools/swap bench NAME --json`.
swap_add_bench(NAME exploration SOURCES bench_exploration.cpp
  LIBS swap::planner_core swap::sim_core swap::mapping_core fcl)
swap_add_bench(NAME inspection SOURCES bench_inspection.cpp
  LIBS swap::planner_core swap::sim_core swap::mapping_core fcl)
foreach(t swap_bench_exploration swap_bench_inspection)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE SWAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
