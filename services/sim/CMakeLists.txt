# swap_sim: simulator core (world, ray casting, lidar, camera, coverage, vehicle, replay) and the
# swap_sim executable.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)

add_library(swap_sim_core
  types.cpp
  shapes.cpp
  world.cpp
  ray_caster.cpp
  lidar.cpp
  camera.cpp
  coverage.cpp
  collision.cpp
  vehicle.cpp
  odometry.cpp
  metrics.cpp
  simulator.cpp
  sim_checkpoint.cpp
  world_check.cpp
  replay.cpp
)
add_library(swap::sim_core ALIAS swap_sim_core)
target_include_directories(swap_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swap_sim_core
  PUBLIC Eigen3::Eigen swap::core swap::io swap::sensor
  PRIVATE embree TBB::tbb yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_features(swap_sim_core PUBLIC cxx_std_17)

# The emulated PX4 (vehicle px4) and its DDS link.
add_library(swap_sim_px4 px4_autopilot.cpp px4_link.cpp)
target_link_libraries(swap_sim_px4 PUBLIC swap::px4 swap::core)
target_include_directories(swap_sim_px4 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The DDS node: clock, vehicle state, clouds, camera views, metrics; flies path commands.
add_library(swap_sim_node sim_node.cpp)
target_link_libraries(swap_sim_node PUBLIC swap::sim_core swap::dds swap_sim_px4)

add_executable(swap_sim main.cpp)
target_link_libraries(swap_sim PRIVATE swap_sim_node)

# Source tree root, so tests find config/worlds without installing.
set(SWAP_SIM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../..)

swap_add_unit_test(NAME sim_world_test SOURCES world_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_lidar_test SOURCES lidar_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_coverage_test SOURCES coverage_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_collision_test SOURCES collision_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_vehicle_test SOURCES vehicle_test.cpp odometry_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_replay_test SOURCES replay_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_px4_autopilot_test SOURCES px4_autopilot_test.cpp LIBS swap_sim_px4)
swap_add_unit_test(NAME sim_open_requests_test SOURCES open_requests_test.cpp LIBS swap::sim_core)
swap_add_unit_test(NAME sim_simulator_test SOURCES simulator_test.cpp sim_checkpoint_test.cpp LIBS swap::sim_core)
foreach(t sim_world_test sim_replay_test sim_simulator_test)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE SWAP_SOURCE_DIR="${SWAP_SIM_SOURCE_DIR}")
  endif()
endforeach()
if(TARGET sim_replay_test)
  target_compile_definitions(sim_replay_test PRIVATE SWAP_SIM_EXE="$<TARGET_FILE:swap_sim>")
  add_dependencies(sim_replay_test swap_sim)
endif()

