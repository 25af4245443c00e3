add_subdirectory(core)
add_subdirectory(dds)
add_subdirectory(map)
add_subdirectory(tsp)
