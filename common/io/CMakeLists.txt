# swap::io - mesh and cloud files: one hardened parser per format (PLY ascii/binary, OFF, OBJ, XYZ;
# PCD through PCL's reader after a header check), shared by the simulator, meshing and tools.
# PCL is confined to cloud_pcd.cpp (an object library keeps its flags on that one TU).
find_package(PCL REQUIRED COMPONENTS common io)

add_library(swap_io_pcl OBJECT cloud_pcd.cpp)
target_include_directories(swap_io_pcl PRIVATE ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_io_pcl PRIVATE ${PCL_LIBRARIES} Eigen3::Eigen)
set_target_properties(swap_io_pcl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(swap_io ply.cpp mesh_file.cpp cloud_file.cpp)
add_library(swap::io ALIAS swap_io)
target_include_directories(swap_io PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(swap_io PUBLIC Eigen3::Eigen PRIVATE swap_io_pcl)

swap_add_unit_test(NAME io_test SOURCES mesh_file_test.cpp cloud_file_test.cpp LIBS swap::io)
