# swap_supervisor: the mission state machine (behaviour switching, budgets, failsafes) and its
# collaborators as a pure library; the DDS node and main live beside it and only translate
# messages to calls.

add_library(swap_supervisor_core
  mission_types.cpp
  mission_state.cpp
  timeline.cpp
  service_watch.cpp
  plan_exchange.cpp
  mission_budget.cpp
  semantic_scheduler.cpp
  mission_state_machine.cpp
  mission_status.cpp
  mission_checkpoint.cpp
  flown_path.cpp
)
add_library(swap::supervisor_core ALIAS swap_supervisor_core)
target_include_directories(swap_supervisor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(swap_supervisor_core PUBLIC cxx_std_17)
# swap::msgs for the IDL's enums, which the supervisor's are pinned to and named by.
target_link_libraries(swap_supervisor_core PUBLIC swap::core swap::msgs PRIVATE nlohmann_json::nlohmann_json)

# The machine's tests (its transitions, its rounds of semantics, whole missions against a fake
# world) and one file per collaborator.
swap_add_unit_test(NAME supervisor_test
  SOURCES mission_state_machine_test.cpp semantic_rounds_test.cpp whole_mission_test.cpp mission_checkpoint_test.cpp
          semantic_scheduler_test.cpp plan_exchange_test.cpp service_watch_test.cpp mission_budget_test.cpp
          timeline_test.cpp flown_path_test.cpp
  LIBS swap::supervisor_core)

add_library(swap_supervisor_node supervisor_node.cpp)
target_link_libraries(swap_supervisor_node PUBLIC swap::supervisor_core swap::dds)
add_executable(swap_supervisor main.cpp)
target_link_libraries(swap_supervisor PRIVATE swap_supervisor_node)
