# Deployment: the Debian package and the systemd units, tested on what a robot would install.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# CPack packages this build tree (binaries stripped), dpkg-deb unpacks it, and a small-world
# mission runs from the unpacked files only, with the source tree hidden.
add_test(NAME deploy.package COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_package.py
         --build ${CMAKE_BINARY_DIR} --source ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.package PROPERTIES LABELS "integration;deploy;mission" TIMEOUT 900)

# The systemd units, verified offline against a real install tree of this build (DESTDIR, the
# same rules as the package): `systemd-analyze verify` clean, `security --offline=yes` <= 4.0.
set(units_root ${CMAKE_CURRENT_BINARY_DIR}/units-root)
add_test(NAME deploy.units COMMAND sh -c
         "rm -rf '${units_root}' && DESTDIR='${units_root}' '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix /usr --strip >/dev/null && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/test_units.py' --root '${units_root}' --units '${PROJECT_SOURCE_DIR}/deploy/systemd'")
set_tests_properties(deploy.units PROPERTIES LABELS "deploy" TIMEOUT 300)
