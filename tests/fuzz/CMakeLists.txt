# Slow tier: libFuzzer over every file parser that takes outside input (run_parsers_fuzz.sh builds
# with clang from Debian, outside the project's compiler), bounded time, corpus kept in corpus/.
add_test(NAME slow.parsers_fuzz COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_parsers_fuzz.sh 60
         ${CMAKE_BINARY_DIR}/fuzz/parsers ${CMAKE_BINARY_DIR}/generated)
set_tests_properties(slow.parsers_fuzz PROPERTIES LABELS "slow;fuzz" TIMEOUT 400)
