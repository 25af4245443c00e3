# swap::map - the volumetric map replica every map consumer (planner, meshing, tools) keeps.
add_library(swap_map map_replica.cpp)
add_library(swap::map ALIAS swap_map)
target_include_directories(swap_map PUBLIC ${PROJECT_SOURCE_DIR}/common ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(swap_map PUBLIC swap::core swap::msgs ${OCTOMAP_LIBRARIES})

swap_add_unit_test(NAME map_replica_test SOURCES map_replica_test.cpp LIBS swap::map)
