#pragma once
// Private POSIX helpers for the blob store: an owning file descriptor and the few calls that
// need retry-on-EINTR loops and errno-to-Error translation. std::fstream offers neither fsync
// nor positional reads, which atomic, durable commits and range reads need.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "seampath/artifacts/error.hpp"

namespace seampath::artifacts::posix {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = other.release();
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset();

 private:
  int fd_ = -1;
};

// Error{io_error} (or not_found for ENOENT) describing the current errno.
Error errno_error(std::string_view what, const std::filesystem::path& path);

Result<UniqueFd> open_read(const std::filesystem::path& path);
Result<std::uint64_t> file_size(int fd, const std::filesystem::path& path);
Result<void> write_all(int fd, std::string_view data, const std::filesystem::path& path);
// Reads exactly `length` bytes starting at `offset`; a short file is an io_error.
Result<std::string> read_at(int fd, std::uint64_t offset, std::uint64_t length,
                            const std::filesystem::path& path);
Result<void> fsync_fd(int fd, const std::filesystem::path& path);
// Makes a rename or create inside `dir` durable.
Result<void> fsync_dir(const std::filesystem::path& dir);
// mkdir that treats "already exists" as success; returns whether it created the directory.
Result<bool> make_dir(const std::filesystem::path& dir);

}  // namespace seampath::artifacts::posix
