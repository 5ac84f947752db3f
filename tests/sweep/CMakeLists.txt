# seampath_view_sweep: issue 15's view sweep, the job's core calls on generated joints, views,
# noise and placements; used by the view_sweep_test (a grid's corners) and bench_view_sweep (the
# whole grid, the table in docs/performance.md).
seampath_library(seampath_view_sweep
  SOURCES src/view_sweep.cpp
  PUBLIC_DEPS seampath_workpiece seampath_scan_core Eigen3::Eigen
  PRIVATE_DEPS seampath_cad_core seampath_registration_core seampath_path seampath_raycast seampath_geometry)
