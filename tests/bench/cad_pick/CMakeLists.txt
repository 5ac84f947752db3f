# bench_cad_pick: seampath::cad::pick vs raw Embree on the same scene vs Open3D's RaycastingScene.
# A plain executable that prints a table (it is never a timed test).
add_executable(bench_cad_pick bench_cad_pick.cpp raw_embree.cpp)
# The raw baselines split rays over threads exactly as pick() does (seampath/raycast/ray_batches.hpp).
target_link_libraries(bench_cad_pick PRIVATE seampath_cad_core seampath_raycast embree seampath_parallel seampath_warnings)
if(Open3D_FOUND)
  # Open3D's headers stay in one file: they are slow to compile and only this peer needs them.
  target_sources(bench_cad_pick PRIVATE open3d_peer.cpp)
  target_link_libraries(bench_cad_pick PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_cad_pick PRIVATE SEAMPATH_BENCH_OPEN3D=1)
endif()
