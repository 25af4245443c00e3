# swap::tsp - own symmetric TSP solver (the viewpoint ordering of the inspection planner) and
# a TSPLIB reader. No third-party dependencies.
add_library(swap_tsp
  distance_matrix.cpp
  solver.cpp
  tsplib.cpp)
add_library(swap::tsp ALIAS swap_tsp)
target_include_directories(swap_tsp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(swap_tsp PUBLIC cxx_std_17)

# Command-line solver for TSPLIB files: bin/swap_tsp (the target name is taken by the library).
add_executable(swap_tsp_cli swap_tsp_main.cpp)
set_target_properties(swap_tsp_cli PROPERTIES OUTPUT_NAME swap_tsp)
target_link_libraries(swap_tsp_cli PRIVATE swap::tsp swap::core CLI11::CLI11 nlohmann_json::nlohmann_json)

swap_add_unit_test(NAME tsp_solver_test SOURCES solver_test.cpp LIBS swap::tsp)
swap_add_unit_test(NAME tsp_tsplib_test SOURCES tsplib_test.cpp LIBS swap::tsp)
if(TARGET tsp_solver_test)
  # Lets the berlin52 test find ../shared/data/tsplib next to the repository (CI layout).
  target_compile_definitions(tsp_solver_test PRIVATE SWAP_TSP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

