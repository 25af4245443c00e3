# swap::px4 - PX4's DDS interface (release table, topic and type names, frames, vocabulary),
# shared by swap_vehicle_px4 and swap_sim's PX4 emulation.
add_library(swap_px4 px4_interface.cpp px4_types.cpp frames.cpp)
add_library(swap::px4 ALIAS swap_px4)
target_include_directories(swap_px4 PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_px4 PUBLIC swap::px4_msgs swap::dds swap::core)

swap_add_unit_test(NAME px4_test SOURCES frames_test.cpp px4_interface_test.cpp LIBS swap::px4)
