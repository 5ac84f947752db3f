# bench_view_sweep: issue 15's view sweep over its whole grid (joints × locating block × views ×
# stripe angles, noise and placement alternating), the deformed parts, two- and three-view jobs
# and online picking; prints the table of docs/view-sweep.md.
add_executable(bench_view_sweep bench_view_sweep.cpp)
target_link_libraries(bench_view_sweep PRIVATE seampath_view_sweep seampath_workpiece seampath_warnings)
