# swap::map_codec - the map's one codec, on the wire and on disk (deltas, validated snapshot
# reads, crash-safe files) and the voxel vocabulary (classes, key boxes, Morton codes). OctoMap
# only (and swap::core's crash-safe files), no DDS: the mapping core and the fuzzers link it alone.
add_library(swap_map_codec voxel_types.cpp map_codec.cpp)
add_library(swap::map_codec ALIAS swap_map_codec)
target_include_directories(swap_map_codec PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_include_directories(swap_map_codec SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(swap_map_codec PUBLIC ${OCTOMAP_LIBRARIES} swap::core)
target_compile_features(swap_map_codec PUBLIC cxx_std_17)

# swap::map - the volumetric map replica every map consumer (planner, meshing, tools) keeps.
add_library(swap_map map_replica.cpp)
add_library(swap::map ALIAS swap_map)
target_link_libraries(swap_map PUBLIC swap::map_codec swap::core swap::msgs)

swap_add_unit_test(NAME map_replica_test SOURCES map_replica_test.cpp LIBS swap::map)
