# seampath_orchestrator_core: the orchestrator's storage and job logic, free of HTTP. The
# artifact store (blobs + SQLite metadata), the SQLite wrapper, and the job store, plan,
# engine and runner (the engine calls services only through a StepExecutor interface).
seampath_library(seampath_orchestrator_core
  SOURCES
    src/artifact_catalog.cpp
    src/artifact_store.cpp
    src/artifact_upload.cpp
    src/job_engine.cpp
    src/job_model.cpp
    src/job_plan.cpp
    src/job_result.cpp
    src/job_runner.cpp
    src/job_store.cpp
    src/job_view.cpp
    src/sqlite.cpp
    src/timestamp.cpp
  PUBLIC_DEPS seampath_artifacts seampath_geometry_json nlohmann_json::nlohmann_json tl::expected
  PRIVATE_DEPS SQLite::SQLite3 spdlog::spdlog)
