seampath_library(seampath_scan_api
  SOURCES src/routes.cpp src/merge_route.cpp src/request_helpers.cpp src/calibration_codec.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_scan_core seampath_cad_core seampath_service seampath_geometry seampath_imaging)
