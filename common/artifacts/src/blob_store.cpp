#include "seampath/artifacts/blob_store.hpp"

#include <cerrno>
#include <cstdlib>
#include <system_error>

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "blob_layout.hpp"
#include "posix_io.hpp"
#include "seampath/artifacts/sha256.hpp"

namespace seampath::artifacts {
namespace {

namespace fs = std::filesystem;

Error fs_error(std::string_view what, const fs::path& path, const std::error_code& ec) {
  return Error{ErrorCode::io_error, std::string(what) + " " + path.string() + ": " + ec.message()};
}

// Best effort: a temp file we cannot remove now is retried at the next open().
void remove_stale_temp_files(const fs::path& dir, std::chrono::seconds max_age) {
  std::error_code ec;
  const auto cutoff = fs::file_time_type::clock::now() - max_age;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::error_code entry_ec;
    if (entry.is_regular_file(entry_ec) && entry.last_write_time(entry_ec) <= cutoff && !entry_ec) {
      fs::remove(entry.path(), entry_ec);
    }
  }
}

}  // namespace

Result<BlobStore> BlobStore::open(fs::path root, BlobStoreOptions options) {
  std::error_code ec;
  for (const auto& dir : {layout::objects_dir(root), layout::temp_dir(root)}) {
    fs::create_directories(dir, ec);
    if (ec) return tl::make_unexpected(fs_error("cannot create directory", dir, ec));
  }
  remove_stale_temp_files(layout::temp_dir(root), options.stale_temp_after);
  return BlobStore(std::move(root));
}

Result<BlobWriter> BlobStore::begin_write(std::uint64_t max_bytes) const {
  std::string name = (layout::temp_dir(root_) / "upload-XXXXXX").string();
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) return tl::make_unexpected(posix::errno_error("cannot create temp file", name));
  return BlobWriter(root_, fs::path(name), fd, max_bytes);
}

Result<BlobRef> BlobStore::put(std::string_view bytes, std::uint64_t max_bytes) const {
  if (bytes.size() > max_bytes) {
    return fail(ErrorCode::too_large,
                "upload exceeds the limit of " + std::to_string(max_bytes) + " bytes");
  }
  auto id = ArtifactId::from_hex(sha256_hex(bytes));
  if (!id) return tl::make_unexpected(id.error());
  if (auto existing = size(*id); existing && *existing == bytes.size()) {
    return BlobRef{*id, bytes.size()};
  }
  auto writer = begin_write(max_bytes);
  if (!writer) return tl::make_unexpected(writer.error());
  if (auto ok = writer->write(bytes); !ok) return tl::make_unexpected(ok.error());
  return writer->commit();
}

bool BlobStore::exists(const ArtifactId& id) const {
  std::error_code ec;
  return fs::is_regular_file(path(id), ec);
}

Result<std::uint64_t> BlobStore::size(const ArtifactId& id) const {
  struct stat st {};
  const auto file = path(id);
  if (::stat(file.c_str(), &st) != 0) {
    return tl::make_unexpected(posix::errno_error("cannot stat blob", file));
  }
  if (!S_ISREG(st.st_mode)) return fail(ErrorCode::io_error, "not a file: " + file.string());
  return static_cast<std::uint64_t>(st.st_size);
}

Result<std::string> BlobStore::read(const ArtifactId& id) const {
  const auto file = path(id);
  auto fd = posix::open_read(file);
  if (!fd) return tl::make_unexpected(fd.error());
  auto total = posix::file_size(fd->get(), file);
  if (!total) return tl::make_unexpected(total.error());
  return posix::read_at(fd->get(), 0, *total, file);
}

Result<std::string> BlobStore::read_range(const ArtifactId& id, std::uint64_t offset,
                                          std::uint64_t length) const {
  const auto file = path(id);
  auto fd = posix::open_read(file);
  if (!fd) return tl::make_unexpected(fd.error());
  auto total = posix::file_size(fd->get(), file);
  if (!total) return tl::make_unexpected(total.error());
  // Written so that offset + length cannot overflow.
  if (offset > *total || length > *total - offset) {
    return fail(ErrorCode::out_of_range, "range " + std::to_string(offset) + "+" +
                                             std::to_string(length) + " is outside " +
                                             id.str() + " of " + std::to_string(*total) + " bytes");
  }
  return posix::read_at(fd->get(), offset, length, file);
}

fs::path BlobStore::path(const ArtifactId& id) const { return layout::blob_path(root_, id); }

}  // namespace seampath::artifacts
