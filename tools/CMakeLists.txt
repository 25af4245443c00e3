# Ground tools, the benchmarks (tools/bench) and the DDS-Security PKI (tools/pki).
if(SWAP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(swapctl)

# The PKI tool of DDS-Security (tools/pki): CAs, identities, signed governance and permissions.
if(SWAP_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME pki.swap_pki COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pki/test_swap_pki.py)
  set_tests_properties(pki.swap_pki PROPERTIES LABELS "unit;security" TIMEOUT 120)
endif()
