seampath_test(workpiece_test LABEL unit
  SOURCES tjoint_test.cpp demo_cell_test.cpp demo_pipeline_test.cpp
  DEPS seampath_workpiece seampath_scan_core seampath_cad_core seampath_registration_core seampath_mesh seampath_cloud)
# Issue 15's view sweep on the corners of its grid (the whole grid: bench_view_sweep).
seampath_test(view_sweep_test LABEL unit TIMEOUT 600
  SOURCES view_sweep_test.cpp
  DEPS seampath_view_sweep seampath_workpiece)
