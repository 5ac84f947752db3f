include(${PROJECT_SOURCE_DIR}/services/hmi/hmi.cmake)  # the web HMI bundle: target seampath-hmi, SEAMPATH_HMI_DIST
seampath_library(seampath_orchestrator_api
  SOURCES src/artifact_routes.cpp src/hmi_routes.cpp src/job_events.cpp src/job_json.cpp src/job_routes.cpp src/job_validation.cpp
  PUBLIC_DEPS seampath_http seampath_orchestrator_core
  PRIVATE_DEPS seampath_service seampath_artifacts nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
# The bundle this build makes is the orchestrator's default --hmi-dir ("" without Node.js).
set_source_files_properties(src/hmi_routes.cpp PROPERTIES COMPILE_DEFINITIONS "SEAMPATH_HMI_DEFAULT_DIR=\"${SEAMPATH_HMI_DIST}\"")
