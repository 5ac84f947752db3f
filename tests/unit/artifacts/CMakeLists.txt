seampath_test(test_artifacts LABEL unit
  SOURCES
    test_artifact_id.cpp
    test_blob_store.cpp
    test_lru_cache.cpp
    test_sha256.cpp
  DEPS seampath_artifacts Threads::Threads)
