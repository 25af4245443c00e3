# swap::dds - Fast DDS helpers (participant from XML profiles, typed writer/reader, topics) and the
# service skeleton every process runs in.
add_library(swap_dds participant.cpp service.cpp)
add_library(swap::dds ALIAS swap_dds)
target_include_directories(swap_dds PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_dds PUBLIC swap::core swap::msgs fastrtps PRIVATE PkgConfig::SYSTEMD)
target_compile_definitions(swap_dds PRIVATE SWAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
swap_add_unit_test(NAME dds_test SOURCES dds_test.cpp LIBS swap::dds)
