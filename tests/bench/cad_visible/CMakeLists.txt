# bench_cad_visible: visible-surface sampling on a ~1M-triangle height field (depth image + samples).
add_executable(bench_cad_visible bench_cad_visible.cpp)
target_link_libraries(bench_cad_visible PRIVATE seampath_cad_core seampath_mesh seampath_warnings)
