add_executable(swapctl swapctl.cpp recording.cpp)
target_link_libraries(swapctl PRIVATE swap::dds swap::map swap::meshing_core swap::mcap swap::foxglove_core CLI11::CLI11 nlohmann_json::nlohmann_json)
