seampath_test(workpiece_test LABEL unit
  SOURCES tjoint_test.cpp
  DEPS seampath_workpiece)
