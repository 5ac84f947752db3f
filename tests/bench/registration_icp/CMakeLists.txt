# bench_registration_icp: seampath ICP vs PCL 1.13 ICP / ICP with normals vs Open3D 0.16, same clouds.
add_executable(bench_registration_icp bench_registration_icp.cpp bench_scenes.cpp pcl_icp_peer.cpp seampath_icp_peer.cpp)
target_link_libraries(bench_registration_icp PRIVATE seampath_registration_core seampath_cad_core seampath_mesh seampath_cloud
                      pcl_common pcl_kdtree pcl_search pcl_registration seampath_memory seampath_warnings)
target_compile_definitions(bench_registration_icp PRIVATE SEAMPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
if(Open3D_FOUND)
  find_package(OpenMP REQUIRED)
  target_sources(bench_registration_icp PRIVATE open3d_icp_peer.cpp)
  target_link_libraries(bench_registration_icp PRIVATE Open3D::Open3D OpenMP::OpenMP_CXX)
  target_compile_definitions(bench_registration_icp PRIVATE SEAMPATH_BENCH_OPEN3D=1)
endif()
# GCC 12 reports a false -Warray-bounds inside Eigen's SSE cross product as PCL instantiates it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(pcl_icp_peer.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()
