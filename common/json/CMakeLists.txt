seampath_library(seampath_json
  SOURCES src/field_error.cpp src/schema.cpp src/openapi_bundle.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS seampath_proto_json seampath_valijson)
