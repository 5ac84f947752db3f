# Contract tests: each starts real service binaries on ephemeral ports and talks HTTP to them.
add_library(seampath_contract_harness STATIC service_process.cpp)
target_link_libraries(seampath_contract_harness PUBLIC seampath_http seampath_json GTest::gtest seampath_warnings)
target_compile_definitions(seampath_contract_harness PRIVATE SEAMPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")

set(SEAMPATH_SERVICE_BINARIES seampath-orchestrator seampath-cad seampath-scan seampath-registration seampath-export)
seampath_test(contract_shared_endpoints LABEL contract SOURCES shared_endpoints_test.cpp
  DEPS seampath_contract_harness)
seampath_test(contract_orchestrator_artifacts LABEL contract SOURCES orchestrator_artifacts_test.cpp
  DEPS seampath_contract_harness seampath_artifacts)
add_dependencies(contract_shared_endpoints ${SEAMPATH_SERVICE_BINARIES})
add_dependencies(contract_orchestrator_artifacts seampath-orchestrator)
seampath_test(contract_cad LABEL contract SOURCES cad_test.cpp DEPS seampath_contract_harness seampath_artifacts)
add_dependencies(contract_cad seampath-cad)
seampath_test(contract_scan LABEL contract SOURCES scan_test.cpp scan_merge_test.cpp scan_detection_test.cpp
  DEPS seampath_contract_harness seampath_artifacts seampath_scan_core opencv_core opencv_imgcodecs)
add_dependencies(contract_scan seampath-scan)
seampath_test(contract_registration LABEL contract SOURCES registration_test.cpp registration_verify_test.cpp
  DEPS seampath_contract_harness seampath_artifacts seampath_geometry seampath_cad_core)
add_dependencies(contract_registration seampath-registration)
seampath_test(contract_export LABEL contract SOURCES export_test.cpp DEPS seampath_contract_harness seampath_artifacts Eigen3::Eigen)
add_dependencies(contract_export seampath-export)
