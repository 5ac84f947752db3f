seampath_test(test_orchestrator_core LABEL unit
  SOURCES
    artifact_store_test.cpp
    job_engine_test.cpp
    job_store_test.cpp
    job_view_test.cpp
    sqlite_test.cpp
    token_file_test.cpp
  DEPS seampath_orchestrator_core seampath_service Threads::Threads)
# temp_dir.hpp is shared with the artifacts tests rather than copied.
target_include_directories(test_orchestrator_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../artifacts)
