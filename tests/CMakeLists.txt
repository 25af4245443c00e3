add_subdirectory(interop/cyclone)   # swap_cyclone_probe; skipped with a message without Cyclone DDS
add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(fuzz)
