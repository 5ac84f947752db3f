seampath_library(seampath_orchestrator_api
  SOURCES src/artifact_routes.cpp src/job_events.cpp src/job_json.cpp src/job_routes.cpp src/job_validation.cpp
  PUBLIC_DEPS seampath_http seampath_orchestrator_core
  PRIVATE_DEPS seampath_service seampath_artifacts nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
