# swap::dds - Fast DDS helpers (participant from XML profiles, typed writer/reader, topics) and the
# service skeleton every process runs in.
find_package(OpenSSL REQUIRED)  # DDS-Security: identity and permissions checks before Fast DDS's
add_library(swap_dds validation.cpp rejections.cpp participant.cpp security.cpp service.cpp peer_watch.cpp mission_command.cpp)
add_library(swap::dds ALIAS swap_dds)
target_include_directories(swap_dds PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_dds PUBLIC swap::core swap::msgs fastrtps PRIVATE PkgConfig::SYSTEMD OpenSSL::Crypto CLI11::CLI11)

swap_add_unit_test(NAME dds_test SOURCES dds_test.cpp LIBS swap::dds)
if(TARGET dds_test)
  target_compile_definitions(dds_test PRIVATE SWAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # the PKI tool
endif()
swap_add_unit_test(NAME validation_test SOURCES validation_test.cpp LIBS swap::dds)
if(TARGET validation_test)
  # One real sample of every type: the set the wire round-trip test sends.
  target_include_directories(validation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
endif()
swap_add_unit_test(NAME peer_watch_test SOURCES peer_watch_test.cpp LIBS swap::dds)
