#include "posix_io.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace seampath::artifacts::posix {

void UniqueFd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Error errno_error(std::string_view what, const std::filesystem::path& path) {
  const int err = errno;
  const ErrorCode code = err == ENOENT ? ErrorCode::not_found : ErrorCode::io_error;
  return Error{code, std::string(what) + " " + path.string() + ": " + std::strerror(err)};
}

Result<UniqueFd> open_read(const std::filesystem::path& path) {
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) return tl::make_unexpected(errno_error("cannot open", path));
  return UniqueFd(fd);
}

Result<std::uint64_t> file_size(int fd, const std::filesystem::path& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return tl::make_unexpected(errno_error("cannot stat", path));
  return static_cast<std::uint64_t>(st.st_size);
}

Result<void> write_all(int fd, std::string_view data, const std::filesystem::path& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return tl::make_unexpected(errno_error("cannot write", path));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return {};
}

Result<std::string> read_at(int fd, std::uint64_t offset, std::uint64_t length,
                            const std::filesystem::path& path) {
  std::string out(length, '\0');
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::pread(fd, out.data() + done, out.size() - done,
                              static_cast<off_t>(offset + done));
    if (n < 0) {
      if (errno == EINTR) continue;
      return tl::make_unexpected(errno_error("cannot read", path));
    }
    if (n == 0) return fail(ErrorCode::io_error, "unexpected end of file in " + path.string());
    done += static_cast<std::size_t>(n);
  }
  return out;
}

Result<void> fsync_fd(int fd, const std::filesystem::path& path) {
  int rc;
  do {
    rc = ::fsync(fd);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) return tl::make_unexpected(errno_error("cannot fsync", path));
  return {};
}

Result<void> fsync_dir(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return tl::make_unexpected(errno_error("cannot open directory", dir));
  const UniqueFd owner(fd);
  return fsync_fd(fd, dir);
}

Result<bool> make_dir(const std::filesystem::path& dir) {
  if (::mkdir(dir.c_str(), 0755) == 0) return true;
  if (errno == EEXIST) return false;
  return tl::make_unexpected(errno_error("cannot create directory", dir));
}

}  // namespace seampath::artifacts::posix
