# Helpers that wire a test or a benchmark with one line.
#
#   swap_add_unit_test(NAME foo_test SOURCES foo_test.cpp LIBS swap::foo [LABELS slow])
#   swap_add_bench(NAME dds SOURCES dds_bench.cpp LIBS swap::dds)   -> bin/swap_bench_dds
#
# Unit tests carry the label `unit`; benchmarks are never registered with CTest, so they
# stay out of the pass/fail suite and are run with `tools/swap bench NAME --json`.

function(swap_add_unit_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT SWAP_BUILD_TESTS)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${ARG_NAME}
    PROPERTIES LABELS "unit;${ARG_LABELS}" ENVIRONMENT "SWAP_SECURITY=off"
    DISCOVERY_TIMEOUT 60)
endfunction()

function(swap_add_bench)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT SWAP_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(swap_bench_${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(swap_bench_${ARG_NAME} PRIVATE ${ARG_LIBS})
endfunction()
