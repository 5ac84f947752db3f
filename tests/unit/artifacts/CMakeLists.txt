seampath_test(test_artifacts LABEL unit
  SOURCES
    artifact_id_test.cpp
    blob_store_test.cpp
    lru_cache_test.cpp
    sha256_test.cpp
  DEPS seampath_artifacts Threads::Threads)
