# swap_meshing: per-semantic point clouds, Advancing Front meshes, holes and camera coverage.
#
# CGAL is confined to afsr_reconstructor.cpp and PCL to subsampler.cpp, each in its own object
# library so their compile flags (CGAL's -frounding-math, PCL's definitions and include dirs) stay
# on that one TU. Every header exposes only Eigen / std types.

find_package(PCL REQUIRED COMPONENTS common filters)
find_package(CGAL REQUIRED)

set(SWAP_MESHING_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)

add_library(swap_meshing_cgal OBJECT afsr_reconstructor.cpp)
target_include_directories(swap_meshing_cgal PRIVATE ${SWAP_MESHING_INCLUDE_ROOT})
target_link_libraries(swap_meshing_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
target_compile_definitions(swap_meshing_cgal PRIVATE CGAL_EIGEN3_ENABLED)  # jet fitting (jet_smooth_point_set)
set_target_properties(swap_meshing_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(swap_meshing_pcl OBJECT subsampler.cpp)
target_include_directories(swap_meshing_pcl PRIVATE ${SWAP_MESHING_INCLUDE_ROOT})
target_link_libraries(swap_meshing_pcl PRIVATE ${PCL_LIBRARIES} Eigen3::Eigen)
set_target_properties(swap_meshing_pcl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(swap_meshing_core
  mesh.cpp
  mesh_topology.cpp
  coverage.cpp
  ply_io.cpp
  semantic_mesher.cpp
  offline.cpp
)
add_library(swap::meshing_core ALIAS swap_meshing_core)
target_include_directories(swap_meshing_core PUBLIC ${SWAP_MESHING_INCLUDE_ROOT})
# Object libraries linked PRIVATE contribute their objects; their own dependencies are link-only.
target_link_libraries(swap_meshing_core
  PUBLIC Eigen3::Eigen swap::io swap::core
  PRIVATE swap_meshing_cgal swap_meshing_pcl CLI11::CLI11 nlohmann_json::nlohmann_json)

# The DDS node (ingestion, worker re-meshing, camera marks, publishing, cloud journal).
add_library(swap_meshing_node meshing_node.cpp cloud_journal.cpp)
target_link_libraries(swap_meshing_node PUBLIC swap::meshing_core swap::dds swap::map PRIVATE swap::sensor)

add_executable(swap_meshing main.cpp)
target_link_libraries(swap_meshing PRIVATE swap_meshing_node)

swap_add_unit_test(NAME meshing_reconstruction_test SOURCES reconstruction_test.cpp LIBS swap::meshing_core)
swap_add_unit_test(NAME meshing_coverage_test SOURCES coverage_test.cpp LIBS swap::meshing_core)
swap_add_unit_test(NAME meshing_io_test SOURCES io_test.cpp LIBS swap::meshing_core)
swap_add_unit_test(NAME meshing_journal_test SOURCES cloud_journal_test.cpp LIBS swap_meshing_node)

