#include "seampath/artifacts/blob_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <utility>

#include <sys/stat.h>
#include <unistd.h>

#include "blob_layout.hpp"
#include "posix_io.hpp"

namespace seampath::artifacts {
namespace {

constexpr std::size_t buffer_capacity = 64 * 1024;

}  // namespace

BlobWriter::BlobWriter(std::filesystem::path root, std::filesystem::path temp_path, int fd,
                       std::uint64_t max_bytes)
    : root_(std::move(root)), temp_path_(std::move(temp_path)), fd_(fd), max_bytes_(max_bytes) {
  buffer_.reserve(buffer_capacity);
}

BlobWriter::BlobWriter(BlobWriter&& other) noexcept
    : root_(std::move(other.root_)),
      temp_path_(std::move(other.temp_path_)),
      fd_(std::exchange(other.fd_, -1)),
      max_bytes_(other.max_bytes_),
      written_(other.written_),
      hasher_(std::move(other.hasher_)),
      buffer_(std::move(other.buffer_)),
      state_(std::exchange(other.state_, State::discarded)) {}

BlobWriter& BlobWriter::operator=(BlobWriter&& other) noexcept {
  if (this != &other) {
    abort();
    root_ = std::move(other.root_);
    temp_path_ = std::move(other.temp_path_);
    fd_ = std::exchange(other.fd_, -1);
    max_bytes_ = other.max_bytes_;
    written_ = other.written_;
    hasher_ = std::move(other.hasher_);
    buffer_ = std::move(other.buffer_);
    state_ = std::exchange(other.state_, State::discarded);
  }
  return *this;
}

BlobWriter::~BlobWriter() { abort(); }

void BlobWriter::abort() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (state_ == State::open) ::unlink(temp_path_.c_str());
  if (state_ != State::committed) state_ = State::discarded;
}

Result<void> BlobWriter::write(std::span<const std::byte> chunk) {
  return write(std::string_view(reinterpret_cast<const char*>(chunk.data()), chunk.size()));
}

Result<void> BlobWriter::write(std::string_view chunk) {
  if (state_ != State::open) return fail(ErrorCode::conflict, "upload is no longer open");
  if (chunk.size() > max_bytes_ - written_) {
    abort();
    return fail(ErrorCode::too_large,
                "upload exceeds the limit of " + std::to_string(max_bytes_) + " bytes");
  }
  hasher_.update(chunk);
  written_ += chunk.size();
  if (buffer_.size() + chunk.size() <= buffer_capacity) {
    buffer_.append(chunk);
    return {};
  }
  // Large chunks bypass the buffer instead of being copied through it.
  if (auto ok = flush(); !ok) return ok;
  if (chunk.size() < buffer_capacity) {
    buffer_.append(chunk);
    return {};
  }
  if (auto ok = posix::write_all(fd_, chunk, temp_path_); !ok) {
    abort();
    return ok;
  }
  return {};
}

Result<void> BlobWriter::flush() {
  auto ok = posix::write_all(fd_, buffer_, temp_path_);
  buffer_.clear();
  if (!ok) abort();
  return ok;
}

Result<BlobRef> BlobWriter::commit() {
  if (state_ != State::open) return fail(ErrorCode::conflict, "upload is no longer open");
  auto published = publish();
  if (!published) abort();
  return published;
}

Result<BlobRef> BlobWriter::publish() {
  if (auto ok = flush(); !ok) return tl::make_unexpected(ok.error());
  // Read-only like git objects: a blob never changes once it has an id.
  if (::fchmod(fd_, 0444) != 0) {
    return tl::make_unexpected(posix::errno_error("cannot chmod", temp_path_));
  }
  if (auto ok = posix::fsync_fd(fd_, temp_path_); !ok) return tl::make_unexpected(ok.error());
  ::close(std::exchange(fd_, -1));

  auto id = ArtifactId::from_hex(hasher_.finish());
  if (!id) return tl::make_unexpected(id.error());
  const BlobRef ref{*id, written_};
  const auto shard = layout::shard_dir(root_, ref.id);
  const auto target = layout::blob_path(root_, ref.id);

  auto created = posix::make_dir(shard);
  if (!created) return tl::make_unexpected(created.error());
  if (*created) {
    if (auto ok = posix::fsync_dir(layout::objects_dir(root_)); !ok) {
      return tl::make_unexpected(ok.error());
    }
  }

  // Same bytes, same id: an existing blob of the right size already holds this content. A
  // size mismatch can only be damage from outside, so replace that file.
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
      static_cast<std::uint64_t>(st.st_size) == written_) {
    ::unlink(temp_path_.c_str());
  } else if (std::rename(temp_path_.c_str(), target.c_str()) != 0) {
    return tl::make_unexpected(posix::errno_error("cannot rename into", target));
  }
  state_ = State::committed;
  if (auto ok = posix::fsync_dir(shard); !ok) return tl::make_unexpected(ok.error());
  return ref;
}

}  // namespace seampath::artifacts
