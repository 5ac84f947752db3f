seampath_test(json_test LABEL unit
  SOURCES
    schema_test.cpp
    openapi_test.cpp
    json_request_test.cpp
  DEPS seampath_json seampath_service)
