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
