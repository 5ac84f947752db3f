seampath_library(seampath_export_api
  SOURCES src/routes.cpp src/request_codec.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_export_core seampath_service seampath_geometry_json)
