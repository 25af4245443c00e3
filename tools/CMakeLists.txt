# Ground tools and benchmarks that are not part of one service.
add_subdirectory(bench)
add_subdirectory(swapctl)
