# Install rules and the Debian package (CPack DEB): `tools/swap package` -> build/<preset>/swap_*.deb.
#
#   /usr/bin/swap_*, /usr/bin/swapctl          services and the ground tool
#   /usr/share/swap/{*.yaml,dds/,worlds/,sensors/}  read-only data, found at run time as <bin>/../share/swap
#   /usr/share/swap/web/                       swap_ground's page and the vendored three.js modules
#   /usr/share/swap/foxglove/swap-layout.json  a Foxglove layout for swap_foxglove's scene
#   /etc/swap/*.yaml, /etc/swap/swap.env       conffiles: the site's configuration
#   /lib/systemd/system/swap-*.{service,target}, /usr/lib/sysusers.d/swap.conf
include(GNUInstallDirs)

set(SWAP_INSTALLED_PROGRAMS swap_sim swap_mapping swap_meshing swap_planner swap_supervisor swap_ground swap_vehicle_px4 swap_foxglove swapctl)
install(TARGETS ${SWAP_INSTALLED_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Each service's file, and the robot's range sensor (read by sim, mapping and planner).
set(SWAP_SERVICE_CONFIGS sim mapping meshing planner supervisor ground vehicle_px4 foxglove sensor)
foreach(name IN LISTS SWAP_SERVICE_CONFIGS)
  list(APPEND swap_config_files ${PROJECT_SOURCE_DIR}/config/${name}.yaml)
endforeach()
install(FILES ${swap_config_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/swap)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/dds ${PROJECT_SOURCE_DIR}/config/worlds
                  ${PROJECT_SOURCE_DIR}/config/foxglove ${PROJECT_SOURCE_DIR}/config/sensors DESTINATION ${CMAKE_INSTALL_DATADIR}/swap)
# Built by services/ground (the page, three.js from its npm tarball); swap_ground finds it as <data dir>/web.
install(DIRECTORY ${CMAKE_BINARY_DIR}/share/swap-web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/swap/web)

# Site configuration: absolute paths, so a package puts them in /etc whatever the prefix.
install(FILES ${swap_config_files} ${PROJECT_SOURCE_DIR}/deploy/swap.env DESTINATION /etc/swap)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/systemd/ DESTINATION /lib/systemd/system
        FILES_MATCHING PATTERN "*.service" PATTERN "*.target")
install(FILES ${PROJECT_SOURCE_DIR}/deploy/sysusers/swap.conf DESTINATION /usr/lib/sysusers.d)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME swap)
set(CPACK_PACKAGE_VENDOR "swap")
set(CPACK_PACKAGE_CONTACT "swap developers <swap@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "SWAP semantics-aware exploration and inspection planner (DDS services)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR})
set(CPACK_WARN_ON_ABSOLUTE_INSTALL_DESTINATION OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # no debug info (and no build paths) in the package
# Every file under /etc/swap is a conffile: an upgrade keeps the site's edits.
set(swap_conffiles ${CMAKE_BINARY_DIR}/debian/conffiles)
set(swap_conffile_lines "")
foreach(name IN LISTS SWAP_SERVICE_CONFIGS)
  string(APPEND swap_conffile_lines "/etc/swap/${name}.yaml\n")
endforeach()
string(APPEND swap_conffile_lines "/etc/swap/swap.env\n")
file(WRITE ${swap_conffiles} "${swap_conffile_lines}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${swap_conffiles}
    ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
    ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
    ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
