seampath_test(workpiece_test LABEL unit
  SOURCES tjoint_test.cpp demo_cell_test.cpp demo_pipeline_test.cpp
  DEPS seampath_workpiece seampath_scan_core seampath_cad_core seampath_registration_core seampath_mesh seampath_cloud)
