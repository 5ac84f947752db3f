#pragma once
// Streams one upload into a temp file of a BlobStore while hashing it. Nothing is visible
// under an id until commit() has made the complete file durable and renamed it into place;
// a writer that fails, is aborted or is destroyed uncommitted removes its temp file.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "seampath/artifacts/artifact_id.hpp"
#include "seampath/artifacts/error.hpp"
#include "seampath/artifacts/sha256.hpp"

namespace seampath::artifacts {

struct BlobRef {
  ArtifactId id;
  std::uint64_t size;
};

class BlobWriter {
 public:
  BlobWriter(BlobWriter&& other) noexcept;
  BlobWriter& operator=(BlobWriter&& other) noexcept;
  BlobWriter(const BlobWriter&) = delete;
  BlobWriter& operator=(const BlobWriter&) = delete;
  ~BlobWriter();

  // Appends a chunk. Going past max_bytes fails with too_large; any failure discards the
  // upload, and later calls fail with conflict.
  Result<void> write(std::span<const std::byte> chunk);
  Result<void> write(std::string_view chunk);

  // fsyncs the data, renames it to its content address (keeping an existing blob with the
  // same bytes instead), fsyncs the directory. Callable once.
  Result<BlobRef> commit();

  // Discards the upload now rather than at destruction.
  void abort() noexcept;

  std::uint64_t bytes_written() const noexcept { return written_; }
  std::uint64_t max_bytes() const noexcept { return max_bytes_; }

 private:
  friend class BlobStore;
  BlobWriter(std::filesystem::path root, std::filesystem::path temp_path, int fd,
             std::uint64_t max_bytes);

  Result<void> flush();
  Result<BlobRef> publish();

  enum class State { open, committed, discarded };

  std::filesystem::path root_;
  std::filesystem::path temp_path_;
  int fd_ = -1;
  std::uint64_t max_bytes_ = 0;
  std::uint64_t written_ = 0;
  Sha256 hasher_;
  std::string buffer_;  // batches small chunks into fewer write(2) calls
  State state_ = State::open;
};

}  // namespace seampath::artifacts
