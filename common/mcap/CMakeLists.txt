# swap::mcap - MCAP files (recordings Foxglove, rosbag2 and eProsima's recorder read), written
# from the specification: Debian ships no MCAP library. Compression from Debian's zstd and lz4,
# CRCs from zlib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

add_library(swap_mcap mcap.cpp)
add_library(swap::mcap ALIAS swap_mcap)
target_include_directories(swap_mcap PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_mcap PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

swap_add_unit_test(NAME mcap_test SOURCES mcap_test.cpp LIBS swap::mcap)
