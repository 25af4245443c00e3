# swap_meshing: per-semantic point clouds, Advancing Front meshes, holes and camera coverage.
#
# CGAL is confined to afsr_reconstructor.cpp and PCL to subsampler.cpp; every header exposes only
# Eigen / std types, so the heavy headers are compiled twice in total, not once per user.

find_package(PCL REQUIRED COMPONENTS common filters io)
find_package(CGAL REQUIRED)

add_library(swap_meshing_core
  mesh.cpp
  afsr_reconstructor.cpp
  subsampler.cpp
  mesh_topology.cpp
  coverage.cpp
  ply_io.cpp
  cloud_io.cpp
  semantic_mesher.cpp
  offline.cpp
)
add_library(swap::meshing_core ALIAS swap_meshing_core)
target_include_directories(swap_meshing_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swap_meshing_core
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL ${PCL_LIBRARIES})

add_executable(swap_meshing main.cpp)
target_link_libraries(swap_meshing PRIVATE swap::meshing_core)

swap_add_unit_test(NAME meshing_reconstruction_test SOURCES reconstruction_test.cpp LIBS swap::meshing_core)
swap_add_unit_test(NAME meshing_coverage_test SOURCES coverage_test.cpp LIBS swap::meshing_core)
swap_add_unit_test(NAME meshing_io_test SOURCES io_test.cpp LIBS swap::meshing_core)

swap_add_bench(NAME meshing SOURCES bench_meshing.cpp LIBS swap::meshing_core)
