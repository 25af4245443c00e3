# swap_planner: the three SWAP behaviours (exploration, hole coverage, inspection)
# as a pure library over an occupancy grid mirrored from the map replica, plus the DDS node.
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)  # no CMake target: ${OMPL_INCLUDE_DIRS} / ${OMPL_LIBRARIES}

add_library(swap_planner_core occupancy_grid.cpp collision.cpp graph.cpp gain.cpp exploration_planner.cpp
  plan_types.cpp inspection_planner.cpp hole_coverage_planner.cpp point_to_point.cpp)
add_library(swap::planner_core ALIAS swap_planner_core)
target_include_directories(swap_planner_core PUBLIC ${PROJECT_SOURCE_DIR}/services ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(swap_planner_core PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(swap_planner_core PUBLIC swap::core ${OCTOMAP_LIBRARIES} PRIVATE swap::tsp fcl ${OMPL_LIBRARIES} Threads::Threads)

swap_add_unit_test(NAME planner_test
  SOURCES occupancy_grid_test.cpp collision_test.cpp graph_test.cpp gain_test.cpp exploration_planner_test.cpp
          semantic_planners_test.cpp point_to_point_test.cpp
  LIBS swap::planner_core)

add_library(swap_planner_node planner_node.cpp)
target_link_libraries(swap_planner_node PUBLIC swap::planner_core swap::map swap::dds swap::sensor)
add_executable(swap_planner main.cpp)
target_link_libraries(swap_planner PRIVATE swap_planner_node)
