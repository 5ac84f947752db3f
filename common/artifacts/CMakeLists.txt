# seampath_artifacts: artifact ids, SHA-256, the content-addressed blob store, the LRU cache, the artifact
# client (HTTP or directory) and the one mapping of artifact errors to HTTP status.
seampath_library(seampath_artifacts
  SOURCES
    src/artifact_id.cpp
    src/blob_store.cpp
    src/blob_writer.cpp
    src/error.cpp
    src/posix_io.cpp
    src/sha256.cpp
    src/error_status.cpp
    src/http_artifact_client.cpp
    src/dir_artifact_client.cpp
  PUBLIC_DEPS tl::expected seampath_http
  PRIVATE_DEPS OpenSSL::Crypto nlohmann_json::nlohmann_json)
