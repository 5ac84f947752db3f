#include "seampath/orchestrator/artifact_store.hpp"

#include <system_error>

#include "artifact_store_state.hpp"

namespace seampath::orchestrator {
namespace {

namespace fs = std::filesystem;
using artifacts::ErrorCode;
using artifacts::Result;

std::string or_default(std::string media_type) {
  if (media_type.empty()) return std::string(ArtifactStore::default_media_type);
  return media_type;
}

}  // namespace

Result<ArtifactStore> ArtifactStore::open(const fs::path& data_dir,
                                          std::uint64_t max_artifact_bytes) {
  std::error_code ec;
  fs::create_directories(data_dir, ec);
  if (ec) {
    return artifacts::fail(ErrorCode::io_error,
                           "cannot create data dir " + data_dir.string() + ": " + ec.message());
  }
  auto blobs = artifacts::BlobStore::open(data_dir / "blobs");
  if (!blobs) return tl::make_unexpected(blobs.error());
  auto catalog = ArtifactCatalog::open(data_dir / "seampath.db");
  if (!catalog) return tl::make_unexpected(catalog.error());
  return ArtifactStore(std::make_shared<ArtifactStoreState>(
      ArtifactStoreState{std::move(*blobs), std::move(*catalog), max_artifact_bytes}));
}

Result<ArtifactUpload> ArtifactStore::begin_upload(std::string media_type) {
  auto writer = state_->blobs.begin_write(state_->max_artifact_bytes);
  if (!writer) return tl::make_unexpected(writer.error());
  return ArtifactUpload(state_, std::move(*writer), or_default(std::move(media_type)));
}

Result<ArtifactInfo> ArtifactStore::put(std::string_view bytes, std::string media_type) {
  auto blob = state_->blobs.put(bytes, state_->max_artifact_bytes);
  if (!blob) return tl::make_unexpected(blob.error());
  return state_->record(*blob, or_default(std::move(media_type)));
}

Result<ArtifactInfo> ArtifactStore::info(const artifacts::ArtifactId& id) const {
  return state_->catalog->find(id);
}

// Reads answer only for artifacts with metadata, so a blob left without a row by a crash
// stays invisible until it is uploaded again.
Result<std::string> ArtifactStore::read(const artifacts::ArtifactId& id) const {
  if (auto known = info(id); !known) return tl::make_unexpected(known.error());
  return state_->blobs.read(id);
}

Result<std::string> ArtifactStore::read_range(const artifacts::ArtifactId& id,
                                              std::uint64_t offset, std::uint64_t length) const {
  if (auto known = info(id); !known) return tl::make_unexpected(known.error());
  return state_->blobs.read_range(id, offset, length);
}

fs::path ArtifactStore::blob_path(const artifacts::ArtifactId& id) const {
  return state_->blobs.path(id);
}

std::uint64_t ArtifactStore::max_artifact_bytes() const noexcept {
  return state_->max_artifact_bytes;
}

}  // namespace seampath::orchestrator
