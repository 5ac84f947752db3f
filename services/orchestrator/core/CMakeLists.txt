# seampath_orchestrator_core: the orchestrator's storage, free of HTTP. The artifact store
# (blobs + SQLite metadata) and the SQLite wrapper that the job store reuses.
seampath_library(seampath_orchestrator_core
  SOURCES
    src/artifact_catalog.cpp
    src/artifact_store.cpp
    src/artifact_upload.cpp
    src/sqlite.cpp
    src/timestamp.cpp
  PUBLIC_DEPS seampath_artifacts tl::expected
  PRIVATE_DEPS SQLite::SQLite3)
