add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(fuzz)
