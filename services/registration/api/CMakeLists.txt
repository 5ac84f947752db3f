# seampath_registration_api: the HTTP shell of the registration service (POST /v1/register,
# POST /v1/verify) over seampath_registration_core.
seampath_library(seampath_registration_api
  SOURCES src/routes.cpp src/verify_route.cpp src/request_inputs.cpp src/artifact_inputs.cpp src/surface_cache.cpp
          src/control_point_codec.cpp src/result_codec.cpp src/problems.cpp
  PUBLIC_DEPS seampath_http seampath_artifacts
  PRIVATE_DEPS seampath_registration_core seampath_mesh seampath_cloud seampath_path seampath_service
    seampath_geometry_json)
