add_subdirectory(interop/cyclone)   # swap_cyclone_probe; skipped with a message without Cyclone DDS
add_subdirectory(integration)
add_subdirectory(deploy)
add_subdirectory(fuzz)

# No function body over 100 lines outside unit tests and benchmarks (CONTRIBUTING.md), counted as
# clang-tidy's readability-function-size counts it, without needing clang-tidy or a build.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit.function_size
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_function_size.py
                 ${PROJECT_SOURCE_DIR}/services ${PROJECT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(unit.function_size PROPERTIES LABELS "unit" TIMEOUT 60)
