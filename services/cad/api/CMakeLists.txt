seampath_library(seampath_cad_api
  SOURCES src/routes.cpp src/mesh_cache.cpp src/cad_codec.cpp src/cad_problems.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_cad_core seampath_service seampath_geometry seampath_imaging fmt::fmt)
