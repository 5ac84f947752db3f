# seampath_workpiece: sample workpieces and the demo cell for the sample job and the end-to-end
# tests; seampath-workpiece writes them out (PLY mesh, cell JSON).
seampath_library(seampath_workpiece
  SOURCES src/tjoint.cpp src/demo_cell.cpp src/joints.cpp
  PUBLIC_DEPS seampath_geometry seampath_scan_core
  PRIVATE_DEPS seampath_cloud seampath_geometry_json)
add_executable(seampath-workpiece src/main.cpp)
target_link_libraries(seampath-workpiece PRIVATE seampath_workpiece seampath_cloud seampath_geometry_json seampath_warnings)
