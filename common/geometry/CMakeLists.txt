# seampath_geometry: the Eigen value types of every service (poses, boxes, meshes, clouds),
# primitives and units. No JSON here: the codecs are seampath_geometry_json.
seampath_library(seampath_geometry
  SOURCES
    src/types.cpp
    src/primitives.cpp
    src/units.cpp
  PUBLIC_DEPS
    Eigen3::Eigen)
