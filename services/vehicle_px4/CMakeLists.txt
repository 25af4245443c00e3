# swap_vehicle_px4: the PX4 vehicle bridge. The decisions (setpoint follower, safety limits,
# commands with acks, the offboard state machine, frames, the format check) are a pure library;
# the DDS node and main translate.
add_library(swap_vehicle_px4_core
  setpoint_follower.cpp
  safety_limits.cpp
  command_sender.cpp
  local_frame.cpp
  format_check.cpp
  offboard_controller.cpp
)
target_include_directories(swap_vehicle_px4_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swap_vehicle_px4_core PUBLIC swap::px4 swap::core)

add_library(swap_vehicle_px4_node bridge_node.cpp)
target_link_libraries(swap_vehicle_px4_node PUBLIC swap_vehicle_px4_core swap::dds)

add_executable(swap_vehicle_px4 main.cpp)
target_link_libraries(swap_vehicle_px4 PRIVATE swap_vehicle_px4_node)

swap_add_unit_test(NAME vehicle_px4_test
  SOURCES setpoint_follower_test.cpp safety_limits_test.cpp command_sender_test.cpp local_frame_test.cpp
          format_check_test.cpp offboard_controller_test.cpp
  LIBS swap_vehicle_px4_core swap_sim_px4)
