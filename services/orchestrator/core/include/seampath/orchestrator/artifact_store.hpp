#pragma once
// The orchestrator's artifact store (DESIGN.md §1, §5): content-addressed blobs under
// <data-dir>/blobs plus one metadata row per artifact in <data-dir>/seampath.db.
//
// Same bytes, same id: uploading bytes already stored returns the existing artifact, and its
// metadata stays that of the first upload (the first media type wins), because an id names
// content and one id cannot carry two media types.
//
// Thread safety: every method may be called concurrently; the store is cheap to move.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "seampath/artifacts/artifact_id.hpp"
#include "seampath/artifacts/error.hpp"
#include "seampath/orchestrator/artifact_info.hpp"
#include "seampath/orchestrator/artifact_upload.hpp"

namespace seampath::orchestrator {

class ArtifactStore {
 public:
  // Used when an upload names no media type.
  static constexpr std::string_view default_media_type = "application/octet-stream";

  // Creates <data_dir>, its blobs/ and the database as needed; cleans up stale temp files.
  static artifacts::Result<ArtifactStore> open(const std::filesystem::path& data_dir,
                                               std::uint64_t max_artifact_bytes);

  artifacts::Result<ArtifactUpload> begin_upload(std::string media_type);
  artifacts::Result<ArtifactInfo> put(std::string_view bytes, std::string media_type);

  // not_found for an id that was never uploaded.
  artifacts::Result<ArtifactInfo> info(const artifacts::ArtifactId& id) const;
  artifacts::Result<std::string> read(const artifacts::ArtifactId& id) const;
  artifacts::Result<std::string> read_range(const artifacts::ArtifactId& id, std::uint64_t offset,
                                            std::uint64_t length) const;
  // The blob file, for handlers that stream it instead of reading it into memory.
  std::filesystem::path blob_path(const artifacts::ArtifactId& id) const;

  std::uint64_t max_artifact_bytes() const noexcept;

 private:
  explicit ArtifactStore(std::shared_ptr<ArtifactStoreState> state) : state_(std::move(state)) {}
  std::shared_ptr<ArtifactStoreState> state_;
};

}  // namespace seampath::orchestrator
