# Multi-process integration tests: real processes over real Fast DDS, driven by tests/harness.
add_executable(swap_msg_probe msg_probe.cpp)
target_link_libraries(swap_msg_probe PRIVATE swap::dds)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

function(swap_add_integration_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "ARGS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "integration;${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

swap_add_integration_test(integration.dds_roundtrip test_dds_roundtrip.py
  ARGS --probe $<TARGET_FILE:swap_msg_probe> --config ${CMAKE_CURRENT_SOURCE_DIR}/probe.yaml)
swap_add_integration_test(integration.config_errors test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_msg_probe> --service-args check --valid ${CMAKE_CURRENT_SOURCE_DIR}/probe.yaml)
swap_add_integration_test(integration.config_errors.planner test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_planner> --valid ${PROJECT_SOURCE_DIR}/config/planner.yaml)

add_executable(swap_sim_driver sim_driver.cpp)
target_link_libraries(swap_sim_driver PRIVATE swap::dds)
swap_add_integration_test(integration.sim_dds test_sim_dds.py
  ARGS --sim $<TARGET_FILE:swap_sim> --driver $<TARGET_FILE:swap_sim_driver>
       --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)
swap_add_integration_test(integration.config_errors.sim test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_sim> --valid ${PROJECT_SOURCE_DIR}/config/sim.yaml)
swap_add_integration_test(integration.config_errors.supervisor test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_supervisor> --valid ${PROJECT_SOURCE_DIR}/config/supervisor.yaml)
swap_add_integration_test(integration.config_errors.meshing test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_meshing> --valid ${PROJECT_SOURCE_DIR}/config/meshing.yaml)
swap_add_integration_test(integration.config_errors.mapping test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_mapping> --valid ${PROJECT_SOURCE_DIR}/config/mapping.yaml)
