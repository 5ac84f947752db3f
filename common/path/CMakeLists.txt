# seampath_path: the control points' tool frames and the paper's angles (build_path). Built by
# cad from picks, decoded again by registration from the path it is sent.
seampath_library(seampath_path
  SOURCES src/tool_frames.cpp
  PUBLIC_DEPS seampath_geometry tl::expected Eigen3::Eigen)
