# seampath_geometry: Eigen-based geometry types (pose, box, mesh, cloud) and their JSON codec
# (DESIGN.md §2). Every service links it, so it stays free of I/O and HTTP.
seampath_library(seampath_geometry
  SOURCES
    src/types.cpp
    src/json_codec.cpp
    src/ply.cpp
    src/primitives.cpp
  PUBLIC_DEPS
    Eigen3::Eigen
    nlohmann_json::nlohmann_json
    tl::expected
    seampath_json)
