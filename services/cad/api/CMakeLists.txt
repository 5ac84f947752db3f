seampath_library(seampath_cad_api
  SOURCES src/routes.cpp src/mesh_cache.cpp src/cad_codec.cpp src/cad_problems.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_cad_core seampath_mesh seampath_cloud seampath_path seampath_service seampath_geometry_json
    seampath_imaging fmt::fmt)
