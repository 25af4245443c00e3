# Every third-party dependency is found here, once, and exposed as an imported target.
# All come from Debian 12 packages (see tools/swap, `deps`).

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

find_program(FASTDDSGEN fastddsgen REQUIRED)

if(SWAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(SWAP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Robotics libraries (Debian 12).
find_package(octomap REQUIRED)
