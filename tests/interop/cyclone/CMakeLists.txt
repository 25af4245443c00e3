# swap_cyclone_probe: a Cyclone DDS (Debian's cyclonedds-dev 0.10) participant that reads and
# commands a running swap mission, to prove that another DDS vendor speaks swap's wire (issue #18).
#
# Standalone:  cmake -S tests/interop/cyclone -B /tmp/cyclone-build -G Ninja && cmake --build /tmp/cyclone-build
# In swap:     add_subdirectory(interop/cyclone) from tests/; without Cyclone DDS it is skipped.
#
# The C types come from swap's own IDL (idl/*.idl) through Cyclone's idlc at build time: no copy.
cmake_minimum_required(VERSION 3.22)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(swap_cyclone_interop LANGUAGES C)
endif()

find_package(CycloneDDS 0.10 QUIET)
# idlc ships in cyclonedds-tools, separately from the library: both are needed.
find_program(SWAP_CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT SWAP_CYCLONE_IDLC)
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the Cyclone DDS interop probe "
                 "and its test are skipped")
  return()
endif()
message(STATUS "Cyclone DDS ${CycloneDDS_VERSION} found: building swap_cyclone_probe (idlc ${SWAP_CYCLONE_IDLC})")

set(SWAP_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../../idl CACHE PATH "swap's IDL files")
get_filename_component(idl_dir ${SWAP_IDL_DIR} ABSOLUTE)
# The probe's topics, the feeder's cloud, and every file they include (mission -> planner -> vehicle -> common).
set(idl_names common vehicle planner mission map semantic sensor)
set(idl_files)
foreach(name IN LISTS idl_names)
  list(APPEND idl_files ${idl_dir}/${name}.idl)
endforeach()

# Not idlc_generate() from CycloneDDS's CMake: its sources would be compiled with the including
# project's warnings (swap's -Wall -Wextra) and it finds idlc with REQUIRED (a hard error).
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources)
foreach(name IN LISTS idl_names)
  add_custom_command(
    OUTPUT ${gen_dir}/${name}.c ${gen_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    # -I: the IDL's own `#include "common.idl"` resolve in idl/, exactly as for fastddsgen.
    # No -x: idlc's default extensibility is final, and every swap type says @final anyway.
    COMMAND ${SWAP_CYCLONE_IDLC} -l c -I ${idl_dir} -o ${gen_dir} ${idl_dir}/${name}.idl
    DEPENDS ${idl_files} ${SWAP_CYCLONE_IDLC}
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.c)
endforeach()

add_library(swap_cyclone_msgs STATIC ${gen_sources})
target_include_directories(swap_cyclone_msgs PUBLIC ${gen_dir})
target_link_libraries(swap_cyclone_msgs PUBLIC CycloneDDS::ddsc)
target_compile_options(swap_cyclone_msgs PRIVATE -w)  # generated code is not ours to warn about

add_executable(swap_cyclone_probe cyclone_probe.c)
target_link_libraries(swap_cyclone_probe PRIVATE swap_cyclone_msgs m)
set_target_properties(swap_cyclone_probe PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(swap_cyclone_probe PRIVATE -Wall -Wextra)

# swap_cyclone_cloud_feeder: a third-party driver feeding a recorded scan to swap_mapping (issue #35).
add_executable(swap_cyclone_cloud_feeder cloud_feeder.c)
target_link_libraries(swap_cyclone_cloud_feeder PRIVATE swap_cyclone_msgs)
set_target_properties(swap_cyclone_cloud_feeder PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(swap_cyclone_cloud_feeder PRIVATE -Wall -Wextra)

# swap_cyclone_px4_peer: a Cyclone DDS program in the place of PX4's Agent (issue #33). Its types
# are the bridge's own PX4 IDL (idl/px4/) with the modules renamed to px4_msgs::msg::dds_, the
# names PX4's px4_msgs give them, so that Cyclone announces PX4's exact type names.
set(SWAP_PX4_IDL_DIR ${idl_dir}/px4)
set(px4_dir ${CMAKE_CURRENT_BINARY_DIR}/px4_idl)
set(px4_gen_sources)
foreach(name px4_common px4_v1_16)
  file(READ ${SWAP_PX4_IDL_DIR}/${name}.idl text)
  string(REPLACE "module px4 {" "module px4_msgs { module msg {" text "${text}")
  string(REPLACE "}; // module px4" "}; }; // module px4_msgs::msg" text "${text}")
  string(REGEX REPLACE "module (common|v1_16) {" "module dds_ {" text "${text}")
  file(WRITE ${px4_dir}/${name}.idl "${text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SWAP_PX4_IDL_DIR}/${name}.idl)
  add_custom_command(
    OUTPUT ${gen_dir}/${name}.c ${gen_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${SWAP_CYCLONE_IDLC} -l c -I ${px4_dir} -o ${gen_dir} ${px4_dir}/${name}.idl
    DEPENDS ${px4_dir}/px4_common.idl ${px4_dir}/${name}.idl ${SWAP_CYCLONE_IDLC}
    COMMENT "idlc px4/${name}.idl (as px4_msgs::msg::dds_)"
    VERBATIM)
  list(APPEND px4_gen_sources ${gen_dir}/${name}.c)
endforeach()
add_library(swap_cyclone_px4_msgs STATIC ${px4_gen_sources})
target_include_directories(swap_cyclone_px4_msgs PUBLIC ${gen_dir})
target_link_libraries(swap_cyclone_px4_msgs PUBLIC CycloneDDS::ddsc)
target_compile_options(swap_cyclone_px4_msgs PRIVATE -w)

add_executable(swap_cyclone_px4_peer px4_peer.c)
target_link_libraries(swap_cyclone_px4_peer PRIVATE swap_cyclone_px4_msgs swap_cyclone_msgs m)
set_target_properties(swap_cyclone_px4_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(swap_cyclone_px4_peer PRIVATE -Wall -Wextra)
