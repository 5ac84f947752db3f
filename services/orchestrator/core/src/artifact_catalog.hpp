#pragma once
// The artifacts table: one row per blob, written after the blob is durable, so a row never
// names a missing blob. A crash in between leaves a blob without a row, which the next
// upload of the same bytes repairs.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string_view>

#include "seampath/artifacts/error.hpp"
#include "seampath/orchestrator/artifact_info.hpp"
#include "seampath/orchestrator/sqlite.hpp"

namespace seampath::orchestrator {

class ArtifactCatalog {
 public:
  // Opens (creating if needed) the database file and the artifacts table.
  static artifacts::Result<std::unique_ptr<ArtifactCatalog>> open(const std::filesystem::path& file);

  // Adds the row unless the id is known; returns the stored row either way, so the first
  // upload's media type and time are kept.
  artifacts::Result<ArtifactInfo> record(const artifacts::ArtifactId& id, std::uint64_t size,
                                         std::string_view media_type,
                                         std::string_view created_at);
  artifacts::Result<ArtifactInfo> find(const artifacts::ArtifactId& id);

  ArtifactCatalog(sqlite::Database db, sqlite::Statement insert, sqlite::Statement select)
      : db_(std::move(db)), insert_(std::move(insert)), select_(std::move(select)) {}

 private:
  artifacts::Result<ArtifactInfo> find_locked(const artifacts::ArtifactId& id);

  std::mutex mutex_;  // one connection, prepared statements reused: one caller at a time
  sqlite::Database db_;
  sqlite::Statement insert_;
  sqlite::Statement select_;
};

}  // namespace seampath::orchestrator
