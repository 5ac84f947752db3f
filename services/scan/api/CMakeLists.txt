seampath_library(seampath_scan_api
  SOURCES src/routes.cpp src/merge_route.cpp src/request_helpers.cpp src/calibration_codec.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_scan_core seampath_mesh seampath_cloud seampath_service seampath_geometry_json seampath_imaging)
