# Benchmarks print figures; they are never timed tests. `cmake --build build --target bench_http`.
add_custom_target(bench_http
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/http_wrk.sh ${PROJECT_BINARY_DIR}
  DEPENDS seampath-orchestrator
  USES_TERMINAL)
