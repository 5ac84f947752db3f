# seampath_orchestrator_steps: the job steps as calls to the cad, scan, registration and export
# services (one small adapter file per service), behind the core's StepExecutor interface.
seampath_library(seampath_orchestrator_steps
  SOURCES
    src/cad_steps.cpp
    src/export_step.cpp
    src/http_step_executor.cpp
    src/scan_steps.cpp
    src/service_call.cpp
    src/verify_step.cpp
  PUBLIC_DEPS seampath_orchestrator_core seampath_http
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)
