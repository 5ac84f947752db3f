seampath_test(test_orchestrator_core LABEL unit
  SOURCES
    test_artifact_store.cpp
    test_job_engine.cpp
    test_job_store.cpp
    test_sqlite.cpp
    test_token_file.cpp
  DEPS seampath_orchestrator_core seampath_service Threads::Threads)
# temp_dir.hpp is shared with the artifacts tests rather than copied.
target_include_directories(test_orchestrator_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../artifacts)
