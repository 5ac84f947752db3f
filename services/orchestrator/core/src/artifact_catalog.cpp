#include "artifact_catalog.hpp"

#include <memory>
#include <string>

namespace seampath::orchestrator {
namespace {

using artifacts::ErrorCode;
using artifacts::Result;

constexpr std::string_view schema = R"sql(
CREATE TABLE IF NOT EXISTS artifacts (
  id         TEXT PRIMARY KEY,  -- "sha256:<64 hex>"
  size       INTEGER NOT NULL,  -- bytes
  media_type TEXT NOT NULL,
  created_at TEXT NOT NULL      -- ISO-8601 UTC
);
)sql";

artifacts::Error database_error(const sqlite::Error& error) {
  return artifacts::Error{error.is_constraint() ? ErrorCode::conflict : ErrorCode::io_error,
                          "artifact database: " + error.message};
}

}  // namespace

Result<std::unique_ptr<ArtifactCatalog>> ArtifactCatalog::open(const std::filesystem::path& file) {
  auto db = sqlite::Database::open(file);
  if (!db) return tl::make_unexpected(database_error(db.error()));
  if (auto ok = db->exec(schema); !ok) return tl::make_unexpected(database_error(ok.error()));
  auto insert = db->prepare(
      "INSERT INTO artifacts (id, size, media_type, created_at) VALUES (?1, ?2, ?3, ?4) "
      "ON CONFLICT (id) DO NOTHING");
  if (!insert) return tl::make_unexpected(database_error(insert.error()));
  auto select = db->prepare("SELECT size, media_type, created_at FROM artifacts WHERE id = ?1");
  if (!select) return tl::make_unexpected(database_error(select.error()));
  return std::make_unique<ArtifactCatalog>(std::move(*db), std::move(*insert), std::move(*select));
}

Result<ArtifactInfo> ArtifactCatalog::record(const artifacts::ArtifactId& id, std::uint64_t size,
                                             std::string_view media_type,
                                             std::string_view created_at) {
  std::lock_guard lock(mutex_);
  insert_.reset();
  const std::string key = id.str();
  auto ok = insert_.bind_all(std::string_view(key), size, media_type, created_at);
  if (ok) ok = insert_.run();
  insert_.reset();
  if (!ok) return tl::make_unexpected(database_error(ok.error()));
  return find_locked(id);
}

Result<ArtifactInfo> ArtifactCatalog::find(const artifacts::ArtifactId& id) {
  std::lock_guard lock(mutex_);
  return find_locked(id);
}

Result<ArtifactInfo> ArtifactCatalog::find_locked(const artifacts::ArtifactId& id) {
  select_.reset();
  const std::string key = id.str();
  if (auto ok = select_.bind(1, std::string_view(key)); !ok) {
    return tl::make_unexpected(database_error(ok.error()));
  }
  auto row = select_.step();
  if (!row) {
    select_.reset();
    return tl::make_unexpected(database_error(row.error()));
  }
  if (!*row) {
    select_.reset();
    return artifacts::fail(ErrorCode::not_found, "no artifact " + key);
  }
  ArtifactInfo info{id, static_cast<std::uint64_t>(select_.column_int64(0)),
                    select_.column_text(1), select_.column_text(2)};
  select_.reset();  // ends the read transaction so WAL checkpoints are not held back
  return info;
}

}  // namespace seampath::orchestrator
