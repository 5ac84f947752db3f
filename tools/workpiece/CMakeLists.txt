# seampath_workpiece: sample workpieces for the demo job and the end-to-end tests;
# seampath-workpiece writes one as a PLY mesh.
seampath_library(seampath_workpiece
  SOURCES src/tjoint.cpp
  PUBLIC_DEPS seampath_geometry)
add_executable(seampath-workpiece src/main.cpp)
target_link_libraries(seampath-workpiece PRIVATE seampath_workpiece seampath_warnings)
