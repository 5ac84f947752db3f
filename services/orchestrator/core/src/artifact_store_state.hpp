#pragma once
// What an ArtifactStore and its uploads share; uploads hold it so a store may be moved or
// dropped while an upload is still running.

#include <cstdint>
#include <memory>
#include <string>

#include "artifact_catalog.hpp"
#include "seampath/artifacts/blob_store.hpp"
#include "seampath/orchestrator/timestamp.hpp"

namespace seampath::orchestrator {

struct ArtifactStoreState {
  artifacts::BlobStore blobs;
  std::unique_ptr<ArtifactCatalog> catalog;
  std::uint64_t max_artifact_bytes;

  // Records a committed blob; the catalog keeps the first upload's row.
  artifacts::Result<ArtifactInfo> record(const artifacts::BlobRef& blob,
                                         const std::string& media_type) {
    return catalog->record(blob.id, blob.size, media_type, utc_now_iso8601());
  }
};

}  // namespace seampath::orchestrator
