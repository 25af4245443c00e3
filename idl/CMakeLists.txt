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
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py wire-check --out ${gen_dir}
          -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_paths}
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/swap_idl.py
  COMMENT "swap_idl.py wire-check"
  VERBATIM)
list(APPEND gen_sources ${gen_dir}/wire_check.cpp ${gen_dir}/enum_names.cpp)
# The walker the checks run on, beside them (the generated header includes it).
configure_file(cdr_walker.hpp ${gen_dir}/cdr_walker.hpp COPYONLY)

add_library(swap_msgs ${gen_sources})
add_library(swap::msgs ALIAS swap_msgs)
target_include_directories(swap_msgs PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(swap_msgs PUBLIC fastcdr fastrtps)
# Generated code is not ours to warn about.
target_compile_options(swap_msgs PRIVATE -w)
