# swap_ground: the ground station's web view. A pure library (the mission view and its JSON, the
# report replay, the HTTP server) plus a thin DDS node and main.

# Debian's libcpp-httplib-dev is the compiled (split) library: its pkg-config flags (TLS, zlib,
# brotli support) shape its classes, so they must be used as given.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB IMPORTED_TARGET cpp-httplib>=0.11)
if(NOT CPP_HTTPLIB_FOUND)
  message(FATAL_ERROR "cpp-httplib not found: install the Debian package libcpp-httplib-dev (tools/swap deps)")
endif()

add_library(swap_ground_core mission_view.cpp report_loader.cpp recording_loader.cpp web_server.cpp)
add_library(swap::ground_core ALIAS swap_ground_core)
target_include_directories(swap_ground_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swap_ground_core PUBLIC swap::map swap::msgs nlohmann_json::nlohmann_json
                                       PRIVATE swap::io swap::mcap swap::dds PkgConfig::CPP_HTTPLIB spdlog::spdlog Threads::Threads)

swap_add_unit_test(NAME ground_view_test SOURCES mission_view_test.cpp web_server_test.cpp
                   LIBS swap::ground_core swap::core PkgConfig::CPP_HTTPLIB LABELS ground)

add_library(swap_ground_node ground_node.cpp)
target_link_libraries(swap_ground_node PUBLIC swap::ground_core swap::dds)
add_executable(swap_ground main.cpp)
target_link_libraries(swap_ground PRIVATE swap_ground_node)

# The page's web root in the build tree: share/swap-web (installed: share/swap/web, see
# findWebRoot). The page is ours; three.js comes from the npm registry's tarball of a pinned
# version, checked against the registry's integrity hash (dist.integrity, base64 -> hex), and
# only the two modules the page imports are kept. Offline: -DSWAP_THREE_TARBALL=/path/three-0.160.0.tgz.
set(SWAP_THREE_VERSION 0.160.0)
set(SWAP_THREE_SHA512
    0cb53c95cd333483e433bac7e7f7b52acd59f2d582191aba83c98fa30743269c35085049314ed4a098c2e8f79f5d6ef3fff4929746f6f860b0d782c1fae0e19e)
set(SWAP_THREE_TARBALL "" CACHE FILEPATH "local three-${SWAP_THREE_VERSION}.tgz (npm) instead of downloading it")
set(three_dir ${CMAKE_BINARY_DIR}/_deps/three-${SWAP_THREE_VERSION})
set(three_tgz ${three_dir}/three-${SWAP_THREE_VERSION}.tgz)
if(SWAP_THREE_TARBALL)
  file(SHA512 ${SWAP_THREE_TARBALL} three_local_hash)
  if(NOT three_local_hash STREQUAL SWAP_THREE_SHA512)
    message(FATAL_ERROR "SWAP_THREE_TARBALL=${SWAP_THREE_TARBALL} is not three ${SWAP_THREE_VERSION} from npm "
                        "(SHA-512 ${three_local_hash}, expected ${SWAP_THREE_SHA512})")
  endif()
  set(three_tgz ${SWAP_THREE_TARBALL})
elseif(NOT EXISTS ${three_tgz})
  set(three_url https://registry.npmjs.org/three/-/three-${SWAP_THREE_VERSION}.tgz)
  message(STATUS "Downloading three.js ${SWAP_THREE_VERSION} for swap_ground's page: ${three_url}")
  file(DOWNLOAD ${three_url} ${three_tgz}.part EXPECTED_HASH SHA512=${SWAP_THREE_SHA512} STATUS three_status
       TIMEOUT 120)
  list(GET three_status 0 three_code)
  if(NOT three_code EQUAL 0)
    list(GET three_status 1 three_message)
    file(REMOVE ${three_tgz}.part)
    message(FATAL_ERROR "Cannot download three.js for swap_ground's page from ${three_url}: ${three_message}. "
                        "Offline, download it elsewhere and configure with -DSWAP_THREE_TARBALL=/path/to/three-${SWAP_THREE_VERSION}.tgz")
  endif()
  file(RENAME ${three_tgz}.part ${three_tgz})
endif()
set(three_modules package/build/three.module.js package/examples/jsm/controls/OrbitControls.js)
if(NOT EXISTS ${three_dir}/package/build/three.module.js)
  file(ARCHIVE_EXTRACT INPUT ${three_tgz} DESTINATION ${three_dir} PATTERNS ${three_modules} package/LICENSE)
endif()

set(SWAP_WEB_ROOT ${CMAKE_BINARY_DIR}/share/swap-web)
set(page_files index.html app.js style.css)
set(web_outputs)
foreach(f IN LISTS page_files)
  add_custom_command(OUTPUT ${SWAP_WEB_ROOT}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/${f} ${SWAP_WEB_ROOT}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
  list(APPEND web_outputs ${SWAP_WEB_ROOT}/${f})
endforeach()
foreach(m three.module.js:package/build/three.module.js OrbitControls.js:package/examples/jsm/controls/OrbitControls.js
          THREE-LICENSE:package/LICENSE)
  string(REPLACE ":" ";" pair ${m})
  list(GET pair 0 name)
  list(GET pair 1 src)
  add_custom_command(OUTPUT ${SWAP_WEB_ROOT}/vendor/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${three_dir}/${src} ${SWAP_WEB_ROOT}/vendor/${name}
    DEPENDS ${three_dir}/${src})
  list(APPEND web_outputs ${SWAP_WEB_ROOT}/vendor/${name})
endforeach()
add_custom_target(swap_ground_web ALL DEPENDS ${web_outputs})
add_dependencies(swap_ground swap_ground_web)
