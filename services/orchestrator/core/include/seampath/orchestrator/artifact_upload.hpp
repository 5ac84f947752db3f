#pragma once
// One streaming upload into the ArtifactStore (POST /v1/artifacts feeds it body chunks).
// Bytes go to a temp file while being hashed; commit() publishes the blob and records its
// metadata. An upload that fails, exceeds the limit or is dropped uncommitted leaves nothing.
// One upload is used by one thread at a time; many uploads may run concurrently.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "seampath/artifacts/blob_writer.hpp"
#include "seampath/artifacts/error.hpp"
#include "seampath/orchestrator/artifact_info.hpp"

namespace seampath::orchestrator {

struct ArtifactStoreState;

class ArtifactUpload {
 public:
  // too_large once the bytes exceed the store's max_artifact_bytes.
  artifacts::Result<void> write(std::span<const std::byte> chunk) { return writer_.write(chunk); }
  artifacts::Result<void> write(std::string_view chunk) { return writer_.write(chunk); }

  // Same bytes as an earlier artifact: returns that artifact's id, media type and time.
  artifacts::Result<ArtifactInfo> commit();
  void abort() noexcept { writer_.abort(); }

  std::uint64_t bytes_written() const noexcept { return writer_.bytes_written(); }
  const std::string& media_type() const noexcept { return media_type_; }

 private:
  friend class ArtifactStore;
  ArtifactUpload(std::shared_ptr<ArtifactStoreState> state, artifacts::BlobWriter writer,
                 std::string media_type)
      : state_(std::move(state)), writer_(std::move(writer)), media_type_(std::move(media_type)) {}

  std::shared_ptr<ArtifactStoreState> state_;  // keeps the store alive while uploading
  artifacts::BlobWriter writer_;
  std::string media_type_;
};

}  // namespace seampath::orchestrator
