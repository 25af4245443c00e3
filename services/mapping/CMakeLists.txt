# swap_mapping core: cloud validation, fast OctoMap integration, map deltas/snapshots/persistence.
# Pure library (no DDS); the DDS node wraps it.

find_package(octomap REQUIRED)

add_library(swap_mapping_core
  cloud_filter.cpp
  integrator.cpp
)
add_library(swap::mapping_core ALIAS swap_mapping_core)
target_include_directories(swap_mapping_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(swap_mapping_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(swap_mapping_core PUBLIC swap::map_codec Threads::Threads)
target_compile_features(swap_mapping_core PUBLIC cxx_std_17)

# Analytic plant-like scene + lidar model: the scan source of the unit tests (the benchmark also
# scans the default world with the simulator's lidar).
add_library(swap_mapping_synthetic synthetic_scene.cpp)
add_library(swap::mapping_synthetic ALIAS swap_mapping_synthetic)
target_link_libraries(swap_mapping_synthetic PUBLIC swap::mapping_core)

# The DDS node and the swap_mapping executable.
add_library(swap_mapping_node mapping_node.cpp)
target_link_libraries(swap_mapping_node PUBLIC swap::mapping_core swap::dds swap::map swap::block_pool PRIVATE swap::sensor)
add_executable(swap_mapping main.cpp)
target_link_libraries(swap_mapping PRIVATE swap_mapping_node)

swap_add_unit_test(NAME mapping_cloud_filter_test SOURCES cloud_filter_test.cpp LIBS swap::mapping_core)
swap_add_unit_test(NAME mapping_integrator_test SOURCES integrator_test.cpp LIBS swap::mapping_synthetic)
swap_add_unit_test(NAME mapping_codec_test SOURCES map_codec_test.cpp LIBS swap::mapping_synthetic)

# libFuzzer target (clang only); run_fuzz.sh builds the same file without CMake.
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  add_executable(swap_mapping_fuzz mapping_fuzz.cpp cloud_filter.cpp integrator.cpp
    ${PROJECT_SOURCE_DIR}/common/map/voxel_types.cpp ${PROJECT_SOURCE_DIR}/common/map/map_codec.cpp
    ${PROJECT_SOURCE_DIR}/common/core/file.cpp ${PROJECT_SOURCE_DIR}/common/core/crc32.cpp
    ${PROJECT_SOURCE_DIR}/common/core/params.cpp)
  target_include_directories(swap_mapping_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/common ${OCTOMAP_INCLUDE_DIRS})
  target_compile_options(swap_mapping_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(swap_mapping_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(swap_mapping_fuzz PRIVATE ${OCTOMAP_LIBRARIES} Threads::Threads)
endif()
