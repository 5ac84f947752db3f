# seampath_artifacts: artifact ids, SHA-256, the content-addressed blob store, the LRU cache.
seampath_library(seampath_artifacts
  SOURCES
    src/artifact_id.cpp
    src/blob_store.cpp
    src/blob_writer.cpp
    src/error.cpp
    src/posix_io.cpp
    src/sha256.cpp
  PUBLIC_DEPS tl::expected
  PRIVATE_DEPS OpenSSL::Crypto)
