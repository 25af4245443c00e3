cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's CMake config (via VTK/MPI) probes the C compiler.
project(swap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SWAP_BUILD_TESTS "Build unit and integration tests" ON)
option(SWAP_BUILD_BENCHMARKS "Build benchmarks" ON)
option(SWAP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(SWAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)
# No build-machine path may end up in an installed binary (__FILE__ in asserts and logs, debug
# info): source and build trees are mapped to relative names.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=
                    -ffile-prefix-map=${CMAKE_BINARY_DIR}/=)

# Run-time data (configs, DDS profiles, worlds) is found relative to the executable, at
# <bin>/../share/swap. In a build tree that is a link to the source tree's config/, so built and
# installed binaries resolve it the same way and no path is compiled in.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/config ${CMAKE_BINARY_DIR}/share/swap SYMBOLIC)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(SwapDependencies)
include(SwapTargets)

if(SWAP_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
if(SWAP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(SwapInstall)
