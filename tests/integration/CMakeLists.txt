# Multi-process integration tests: real processes over real Fast DDS, driven by tests/harness.
add_executable(swap_msg_probe msg_probe.cpp)
target_link_libraries(swap_msg_probe PRIVATE swap::dds CLI11::CLI11)
# Malformed and crafted samples to every topic, as raw bytes under swap's type names.
add_executable(swap_hostile_peer hostile_peer.cpp)
target_link_libraries(swap_hostile_peer PRIVATE swap::dds CLI11::CLI11)

find_package(Python3 REQUIRED COMPONENTS Interpreter)

function(swap_add_integration_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "ARGS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "integration;${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

swap_add_integration_test(integration.dds_roundtrip test_dds_roundtrip.py
  ARGS --probe $<TARGET_FILE:swap_msg_probe> --config ${CMAKE_CURRENT_SOURCE_DIR}/probe.yaml)
swap_add_integration_test(integration.config_errors test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_msg_probe> --service-args check --valid ${CMAKE_CURRENT_SOURCE_DIR}/probe.yaml)
swap_add_integration_test(integration.config_errors.planner test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_planner> --valid ${PROJECT_SOURCE_DIR}/config/planner.yaml)

add_executable(swap_sim_driver sim_driver.cpp)
target_link_libraries(swap_sim_driver PRIVATE swap::dds CLI11::CLI11)
swap_add_integration_test(integration.sim_dds test_sim_dds.py
  ARGS --sim $<TARGET_FILE:swap_sim> --driver $<TARGET_FILE:swap_sim_driver>
       --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)
swap_add_integration_test(integration.config_errors.sim test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_sim> --valid ${PROJECT_SOURCE_DIR}/config/sim.yaml)
swap_add_integration_test(integration.config_errors.supervisor test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_supervisor> --valid ${PROJECT_SOURCE_DIR}/config/supervisor.yaml)
swap_add_integration_test(integration.config_errors.meshing test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_meshing> --valid ${PROJECT_SOURCE_DIR}/config/meshing.yaml)
swap_add_integration_test(integration.config_errors.mapping test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_mapping> --valid ${PROJECT_SOURCE_DIR}/config/mapping.yaml)

add_executable(swap_map_probe map_probe.cpp)
target_link_libraries(swap_map_probe PRIVATE swap::dds swap::map swap::mapping_core CLI11::CLI11)
swap_add_integration_test(integration.mapping_faults test_mapping_faults.py TIMEOUT 240
  ARGS --bin $<TARGET_FILE_DIR:swap_map_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --config ${PROJECT_SOURCE_DIR}/config/mapping.yaml)

add_executable(swap_mesh_probe mesh_probe.cpp)
target_link_libraries(swap_mesh_probe PRIVATE swap::dds CLI11::CLI11)
swap_add_integration_test(integration.meshing_restart test_meshing_restart.py TIMEOUT 180
  ARGS --bin $<TARGET_FILE_DIR:swap_mesh_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)

# Real scanned clouds (CGAL's, from libcgal-demo) through the offline mesher at fine and coarse leaves.
swap_add_integration_test(integration.real_scan test_real_scan.py TIMEOUT 300
  ARGS --bin $<TARGET_FILE_DIR:swap_mesh_probe>)

# Full missions in the small world (about 1.5 min each on 2 cores).
swap_add_integration_test(integration.mission test_mission.py TIMEOUT 900 LABELS mission
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --min-coverage 90 --min-explored 500)
swap_add_integration_test(integration.mission_planner_kill test_mission.py TIMEOUT 900 LABELS mission
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --min-coverage 60 --kill-planner)

# Each planner's full small-world mission through tools/demo.py, as a user runs one (summary.json,
# per-semantic ground truth, coverage series).
foreach(planner swap gbplanner gbplanner_mod)
  set(min_coverage 0)
  if(planner STREQUAL swap)
    set(min_coverage 80)
  endif()
  swap_add_integration_test(integration.demo_${planner} test_demo_planners.py TIMEOUT 600 LABELS mission
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
         --planner ${planner} --min-coverage ${min_coverage})
endforeach()

# The demo restarts every service that dies, the supervisor and the simulator included: each is
# SIGKILLed in turn mid-mission and the mission completes.
swap_add_integration_test(integration.demo_restarts test_demo_restarts.py TIMEOUT 900 LABELS mission
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)

# `tools/swap study`: two planners, two short runs each, table, plot and page (tools/study.py).
swap_add_integration_test(integration.study test_study.py TIMEOUT 1200 LABELS mission
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)

# Fault matrix: one service killed (and restarted, as systemd would) or frozen past its lease
# (SIGSTOP, then SIGCONT) mid-mission; the supervisor holds, the mission completes.
foreach(row "kill;mapping" "kill;meshing" "kill;planner" "kill;sim" "kill;supervisor"
            "stop;mapping" "stop;meshing" "stop;planner" "stop;sim" "stop;supervisor")
  list(GET row 0 fault)
  list(GET row 1 service)
  swap_add_integration_test(integration.faults.${fault}_${service} test_faults.py TIMEOUT 900 LABELS "mission;faults"
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
         --fault ${fault} --service ${service})
endforeach()

# Hostile samples on every topic of a live mission (swap_hostile_peer: malformed bytes, values
# out of range, crafted samples): no service dies, the refusals show, the mission completes.
swap_add_integration_test(integration.hostile_samples test_hostile_samples.py TIMEOUT 600 LABELS "mission;faults"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)
swap_add_integration_test(slow.hostile_samples test_hostile_samples.py TIMEOUT 800 LABELS "slow;faults"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --seconds 60 --seed 3)
# The same under DDS-Security, the peers holding an operator's and a ground observer's identities.
swap_add_integration_test(integration.hostile_samples_secure test_hostile_samples.py TIMEOUT 600
  LABELS "security;faults"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --secure --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py)

# A PX4 drone: swap_sim's emulated PX4 flown by swap_vehicle_px4 through PX4's DDS interface, the
# mission and the failsafe rows of the fault matrix (test_px4.py says what each checks).
swap_add_integration_test(integration.px4_mission test_px4.py TIMEOUT 700 LABELS "mission;px4"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)
foreach(row bridge_stall bridge_kill takeover arming_denied odometry_stale odometry_nan ekf_reset layout_mismatch)
  swap_add_integration_test(integration.px4_faults.${row} test_px4.py TIMEOUT 700 LABELS "faults;px4"
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
         --fault ${row})
endforeach()
swap_add_integration_test(integration.config_errors.vehicle_px4 test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_vehicle_px4> --valid ${PROJECT_SOURCE_DIR}/config/vehicle_px4.yaml)
swap_add_integration_test(integration.config_errors.foxglove test_config_errors.py
  ARGS --service $<TARGET_FILE:swap_foxglove> --valid ${PROJECT_SOURCE_DIR}/config/foxglove.yaml)

# Disk-full row: the state directories on a small tmpfs that fills up mid-mission.
swap_add_integration_test(integration.faults.disk_full test_disk_full.py TIMEOUT 900 LABELS "mission;faults"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)

# Robot and ground station in two network namespaces over a veth link that is cut mid-mission.
swap_add_integration_test(integration.two_hosts test_two_hosts.py TIMEOUT 900 LABELS "mission;netns"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)

# DDS-Security with real participants and certificates (tools/pki/swap_pki.py, config/security/access.yaml):
# the negative matrix on one host, a passive capture between two network namespaces, a secure mission.
swap_add_integration_test(integration.security test_security.py TIMEOUT 300 LABELS security
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py --part matrix)
swap_add_integration_test(integration.security_capture test_security.py TIMEOUT 180 LABELS "security;netns"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py --part capture)
# The ground station's meshing stalled: the supervisor waits for the meshes of what mapping has seen.
swap_add_integration_test(integration.mission_stalled_meshing test_mission.py TIMEOUT 900 LABELS mission
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --min-coverage 90 --stall-meshing)

swap_add_integration_test(integration.mission_secure test_mission.py TIMEOUT 900 LABELS "security;mission"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --min-coverage 90 --min-explored 500 --secure --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py
       # Not as fast as possible: secure endpoint matching takes seconds of wall time, which at
       # 10-30x would be minutes of mission time before the planner has its map.
       --real-time-factor 4
       # A peer deaf to the planner for 25 s: the planner restarts its participant by itself.
       --deaf-peer)
# Ten secure missions in a row, every service started at once (the race's best chance), none
# retried: whatever Fast DDS 2.9.1's secure discovery race leaves silent heals by itself.
swap_add_integration_test(slow.secure_missions test_mission.py TIMEOUT 1800 LABELS "slow;security;mission"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --min-coverage 90 --min-explored 500 --secure --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py
       --real-time-factor 4 --missions 10)

# Slow tier: libFuzzer over cloud validation and integration (clang from Debian), bounded time.
add_test(NAME slow.mapping_fuzz COMMAND sh ${PROJECT_SOURCE_DIR}/services/mapping/run_fuzz.sh 60
         ${CMAKE_BINARY_DIR}/fuzz/mapping)
set_tests_properties(slow.mapping_fuzz PROPERTIES LABELS "slow;fuzz" TIMEOUT 400)

# Another DDS vendor (Cyclone DDS 0.10, Debian's cyclonedds-dev) reads, starts and commands a
# mission (INTEROP.md).
if(TARGET swap_cyclone_probe)
  swap_add_integration_test(integration.cyclone_interop test_cyclone_interop.py TIMEOUT 120 LABELS interop
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
         --probe $<TARGET_FILE:swap_cyclone_probe>)
endif()
# A third-party driver (Cyclone DDS) feeds a recorded scan to swap_mapping (INTEROP.md input contract).
if(TARGET swap_cyclone_cloud_feeder)
  swap_add_integration_test(integration.cloud_feeder test_cloud_feeder.py TIMEOUT 120 LABELS interop
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
         --feeder $<TARGET_FILE:swap_cyclone_cloud_feeder>)
endif()
# A Cyclone DDS program in the place of PX4's Agent: the bridge's PX4 wire, checked by another vendor.
if(TARGET swap_cyclone_px4_peer)
  swap_add_integration_test(integration.px4_cyclone test_px4_cyclone.py TIMEOUT 120 LABELS "interop;px4"
    ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --peer $<TARGET_FILE:swap_cyclone_px4_peer>
         --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml --idl ${PROJECT_SOURCE_DIR}/idl)
endif()

# swap_ground's web view of a small-world mission in headless Chromium, and its replay of a report.
swap_add_integration_test(integration.ground_view test_ground_view.py TIMEOUT 240 LABELS ground
  ARGS --bin $<TARGET_FILE_DIR:swap_ground> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml)
swap_add_integration_test(integration.ground_view_secure test_ground_view.py TIMEOUT 300 LABELS "ground;security"
  ARGS --bin $<TARGET_FILE_DIR:swap_ground> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml --secure)

# A small-world mission recorded (swapctl record, MCAP) replays (swapctl play) into swapctl status and
# swap_ground with the live run's final figures, and reads in Foxglove's npm readers (tools/swap deps
# installs them; SWAP_NODE_MODULES elsewhere).
set(SWAP_NODE_MODULES ${PROJECT_SOURCE_DIR}/build/_deps/foxglove-npm/node_modules CACHE PATH
    "node_modules of tests/interop/foxglove/package-lock.json (tools/swap deps installs them)")
swap_add_integration_test(integration.record_play test_record_play.py TIMEOUT 300 LABELS "ground;interop"
  ARGS --bin $<TARGET_FILE_DIR:swap_ground> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --node-modules ${SWAP_NODE_MODULES})

# Foxglove's own WebSocket client (@foxglove/ws-protocol) on a live mission through swap_foxglove.
swap_add_integration_test(integration.foxglove_live test_foxglove.py TIMEOUT 500 LABELS "ground;interop"
  ARGS --bin $<TARGET_FILE_DIR:swap_foxglove> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --node-modules ${SWAP_NODE_MODULES})

# Each service reads its own key only, all as one user: sandboxes as the units set them up.
swap_add_integration_test(integration.key_isolation test_key_isolation.py TIMEOUT 300 LABELS "security;deploy"
  ARGS --bin $<TARGET_FILE_DIR:swap_msg_probe> --world ${PROJECT_SOURCE_DIR}/config/worlds/small_test.yaml
       --pki-tool ${PROJECT_SOURCE_DIR}/tools/pki/swap_pki.py)
