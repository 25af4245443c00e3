# swap_supervisor: the mission state machine (behaviour switching, budgets, failsafes) as a pure
# library; the DDS node and main live beside it and only translate messages to calls.

add_library(swap_supervisor_core
  mission_state_machine.cpp
  mission_checkpoint.cpp
)
add_library(swap::supervisor_core ALIAS swap_supervisor_core)
target_include_directories(swap_supervisor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(swap_supervisor_core PUBLIC cxx_std_17)
target_link_libraries(swap_supervisor_core PUBLIC swap::core PRIVATE nlohmann_json::nlohmann_json)

swap_add_unit_test(NAME supervisor_mission_state_machine_test
  SOURCES mission_state_machine_test.cpp mission_checkpoint_test.cpp
  LIBS swap::supervisor_core)

add_library(swap_supervisor_node supervisor_node.cpp)
target_link_libraries(swap_supervisor_node PUBLIC swap::supervisor_core swap::dds)
add_executable(swap_supervisor main.cpp)
target_link_libraries(swap_supervisor PRIVATE swap_supervisor_node)
