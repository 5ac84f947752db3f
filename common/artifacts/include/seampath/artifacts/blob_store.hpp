#pragma once
// Content-addressed blobs on a local filesystem:
//   <root>/sha256/<first 2 hex>/<remaining 62 hex>   immutable, read-only files
//   <root>/tmp/upload-XXXXXX                         uploads in progress
// Blobs are written once and never modified, so every method is safe to call concurrently,
// from several threads and from several processes sharing the root.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

#include "seampath/artifacts/artifact_id.hpp"
#include "seampath/artifacts/blob_writer.hpp"
#include "seampath/artifacts/error.hpp"

namespace seampath::artifacts {

struct BlobStoreOptions {
  // open() deletes temp files untouched for this long: leftovers of a crashed process. The
  // age keeps it from deleting live uploads of another process sharing the root.
  std::chrono::seconds stale_temp_after{std::chrono::hours(1)};
};

class BlobStore {
 public:
  static constexpr std::uint64_t unlimited = std::numeric_limits<std::uint64_t>::max();

  // Creates the layout under `root` if needed and removes stale temp files.
  static Result<BlobStore> open(std::filesystem::path root, BlobStoreOptions options = {});

  Result<BlobWriter> begin_write(std::uint64_t max_bytes = unlimited) const;
  // Stores `bytes`; skips the write when the blob already exists.
  Result<BlobRef> put(std::string_view bytes, std::uint64_t max_bytes = unlimited) const;

  bool exists(const ArtifactId& id) const;
  Result<std::uint64_t> size(const ArtifactId& id) const;
  Result<std::string> read(const ArtifactId& id) const;
  // Bytes [offset, offset + length); out_of_range unless that lies within the blob.
  Result<std::string> read_range(const ArtifactId& id, std::uint64_t offset,
                                 std::uint64_t length) const;

  // Where the blob of `id` lives (whether or not it exists), e.g. for zero-copy sending.
  std::filesystem::path path(const ArtifactId& id) const;
  const std::filesystem::path& root() const noexcept { return root_; }

 private:
  explicit BlobStore(std::filesystem::path root) : root_(std::move(root)) {}
  std::filesystem::path root_;
};

}  // namespace seampath::artifacts
