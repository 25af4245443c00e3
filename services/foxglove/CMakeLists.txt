# swap_foxglove: swap in Foxglove, live. A pure library (the scene's conversions to Foxglove's
# schemas, the Foxglove WebSocket protocol server on websocketpp) plus a thin DDS node and main.
find_package(Boost REQUIRED)  # websocketpp's transport is Boost.Asio (header-only here)
if(NOT EXISTS /usr/include/websocketpp/server.hpp)
  message(FATAL_ERROR "websocketpp not found: install the Debian package libwebsocketpp-dev (tools/swap deps)")
endif()

add_library(swap_foxglove_core scene.cpp scene_builder.cpp ws_server.cpp)
add_library(swap::foxglove_core ALIAS swap_foxglove_core)
target_include_directories(swap_foxglove_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swap_foxglove_core PUBLIC swap::foxglove_msgs swap::msgs swap::map
                                         PRIVATE Boost::boost nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)

swap_add_unit_test(NAME foxglove_test SOURCES scene_test.cpp scene_builder_test.cpp ws_server_test.cpp
                   LIBS swap::foxglove_core Boost::boost nlohmann_json::nlohmann_json Threads::Threads)

add_library(swap_foxglove_node foxglove_node.cpp)
target_link_libraries(swap_foxglove_node PUBLIC swap::foxglove_core swap::dds)
add_executable(swap_foxglove main.cpp)
target_link_libraries(swap_foxglove PRIVATE swap_foxglove_node)
