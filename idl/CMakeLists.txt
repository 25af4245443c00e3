# The message library: every IDL file is turned into C++ by fastddsgen at build time.
# Generated code goes to the build tree only. `-typeobject` is deliberately not used: with
# Fast DDS 2.9.1 it crashes receivers of types holding sequences of structs.
set(SWAP_IDL_FILES common sim vehicle sensor map semantic planner mission health eval)
set(gen_dir ${CMAKE_BINARY_DIR}/generated/swap_msgs)

set(gen_sources)
foreach(name IN LISTS SWAP_IDL_FILES)
  set(outputs ${gen_dir}/${name}.cxx ${gen_dir}/${name}.h
              ${gen_dir}/${name}PubSubTypes.cxx ${gen_dir}/${name}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${FASTDDSGEN}
            ${CMAKE_CURRENT_SOURCE_DIR}/common.idl ${CMAKE_CURRENT_SOURCE_DIR}/vehicle.idl
            ${CMAKE_CURRENT_SOURCE_DIR}/planner.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

# The wire checks (swap_idl.py): every sample's CDR bytes are walked before fastcdr decodes them;
# and the names of the enums' values, the one table swap prints and parses them by.
set(idl_paths)
foreach(name IN LISTS SWAP_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_custom_command(
  OUTPUT ${gen_dir}/wire_check.hpp ${gen_dir}/wire_check.cpp ${gen_dir}/enum_names.hpp ${gen_dir}/enum_names.cpp
         ${gen_dir}/idl_schemas.hpp ${gen_dir}/idl_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py wire-check --out ${gen_dir}
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py schemas --out ${gen_dir}
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove.idl
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove.idl
  COMMENT "swap_idl.py wire-check, schemas"
  VERBATIM)
list(APPEND gen_sources ${gen_dir}/wire_check.cpp ${gen_dir}/enum_names.cpp ${gen_dir}/idl_schemas.cpp)
# The walker the checks run on, beside them (the generated header includes it).
configure_file(cdr_walker.hpp ${gen_dir}/cdr_walker.hpp COPYONLY)

add_library(swap_msgs ${gen_sources})
add_library(swap::msgs ALIAS swap_msgs)
target_include_directories(swap_msgs PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(swap_msgs PUBLIC fastcdr fastrtps)
# Generated code is not ours to warn about.
target_compile_options(swap_msgs PRIVATE -w)

# PX4's messages (idl/px4/), for the vehicle bridge and the simulator's PX4 emulation: their own
# library, so that no other service compiles or links them. Checked on receipt like swap's
# (px4_wire_check.hpp); format_hash.hpp holds each message's PX4 format hash.
set(SWAP_PX4_IDL_FILES px4_common px4_v1_15 px4_v1_16)
set(px4_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/px4)
set(px4_gen_dir ${CMAKE_BINARY_DIR}/generated/px4_msgs)
set(px4_sources)
set(px4_idl_paths)
foreach(name IN LISTS SWAP_PX4_IDL_FILES)
  list(APPEND px4_idl_paths ${px4_idl_dir}/${name}.idl)
endforeach()
foreach(name IN LISTS SWAP_PX4_IDL_FILES)
  add_custom_command(
    OUTPUT ${px4_gen_dir}/${name}.cxx ${px4_gen_dir}/${name}.h
           ${px4_gen_dir}/${name}PubSubTypes.cxx ${px4_gen_dir}/${name}PubSubTypes.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${px4_gen_dir}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${px4_gen_dir} -I ${px4_idl_dir} ${px4_idl_dir}/${name}.idl
    DEPENDS ${px4_idl_paths} ${FASTDDSGEN}
    COMMENT "fastddsgen px4/${name}.idl"
    VERBATIM)
  list(APPEND px4_sources ${px4_gen_dir}/${name}.cxx ${px4_gen_dir}/${name}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${px4_gen_dir}/px4_wire_check.hpp ${px4_gen_dir}/px4_wire_check.cpp ${px4_gen_dir}/format_hash.hpp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${px4_gen_dir}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py wire-check --out ${px4_gen_dir}
          --header px4_wire_check.hpp --walker swap_msgs/cdr_walker.hpp -I ${px4_idl_dir} ${px4_idl_paths}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py px4-hashes --out ${px4_gen_dir}
          -I ${px4_idl_dir} ${px4_idl_paths}
  DEPENDS ${px4_idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py
  COMMENT "swap_idl.py wire-check, px4-hashes (PX4)"
  VERBATIM)
list(APPEND px4_sources ${px4_gen_dir}/px4_wire_check.cpp)

add_library(swap_px4_msgs ${px4_sources})
add_library(swap::px4_msgs ALIAS swap_px4_msgs)
target_include_directories(swap_px4_msgs PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(swap_px4_msgs PUBLIC swap_msgs fastcdr fastrtps)
target_compile_options(swap_px4_msgs PRIVATE -w)

# Foxglove's 3D schemas (idl/foxglove), for the scene swap_foxglove draws: written by swap only,
# never read from DDS, so no wire check. Their IDL text is in swap_msgs' idlSchema() with swap's.
set(foxglove_gen_dir ${CMAKE_BINARY_DIR}/generated/foxglove_msgs)
add_custom_command(
  OUTPUT ${foxglove_gen_dir}/foxglove.cxx ${foxglove_gen_dir}/foxglove.h
         ${foxglove_gen_dir}/foxglovePubSubTypes.cxx ${foxglove_gen_dir}/foxglovePubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${foxglove_gen_dir}
  COMMAND ${FASTDDSGEN} -replace -cs -d ${foxglove_gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove.idl ${FASTDDSGEN}
  COMMENT "fastddsgen foxglove/foxglove.idl"
  VERBATIM)
add_library(swap_foxglove_msgs ${foxglove_gen_dir}/foxglove.cxx ${foxglove_gen_dir}/foxglovePubSubTypes.cxx)
add_library(swap::foxglove_msgs ALIAS swap_foxglove_msgs)
target_include_directories(swap_foxglove_msgs PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(swap_foxglove_msgs PUBLIC fastcdr fastrtps)
target_compile_options(swap_foxglove_msgs PRIVATE -w)
