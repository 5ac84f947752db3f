seampath_test(http_test LABEL unit
  SOURCES
    message_test.cpp
    router_test.cpp
    problem_metrics_test.cpp
    url_test.cpp
    server_test.cpp
    bearer_auth_test.cpp
  DEPS seampath_http seampath_service)
target_include_directories(http_test PRIVATE ${PROJECT_SOURCE_DIR}/common/http/src)
