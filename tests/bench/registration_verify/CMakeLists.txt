# bench_registration_verify: the whole POST /v1/verify over HTTP on loopback, 100 k and 1 M point
# scans, cold (--surface-cache 0) and with the scan surface cached (issue 5 goal: < 300 ms).
add_executable(bench_registration_verify bench_registration_verify.cpp)
target_link_libraries(bench_registration_verify PRIVATE seampath_contract_harness seampath_artifacts seampath_geometry_json seampath_cloud
                      nlohmann_json::nlohmann_json seampath_warnings)
target_include_directories(bench_registration_verify PRIVATE ${PROJECT_SOURCE_DIR}/tests/contract)
add_dependencies(bench_registration_verify seampath-registration)
