# Each service is a pure library (the algorithms) plus a thin DDS node and main.
add_subdirectory(sim)
add_subdirectory(mapping)
add_subdirectory(planner)
add_subdirectory(supervisor)
add_subdirectory(meshing)
add_subdirectory(ground)
add_subdirectory(vehicle_px4)
add_subdirectory(foxglove)
