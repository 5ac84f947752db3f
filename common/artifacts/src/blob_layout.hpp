#pragma once
// The on-disk layout shared by BlobStore and BlobWriter (see blob_store.hpp).

#include <filesystem>

#include "seampath/artifacts/artifact_id.hpp"

namespace seampath::artifacts::layout {

inline std::filesystem::path objects_dir(const std::filesystem::path& root) {
  return root / "sha256";
}
inline std::filesystem::path temp_dir(const std::filesystem::path& root) { return root / "tmp"; }

// Two-hex-digit shards keep directories small (256 of them, like git's objects/).
inline std::filesystem::path shard_dir(const std::filesystem::path& root, const ArtifactId& id) {
  return objects_dir(root) / id.hex().substr(0, 2);
}
inline std::filesystem::path blob_path(const std::filesystem::path& root, const ArtifactId& id) {
  return shard_dir(root, id) / id.hex().substr(2);
}

}  // namespace seampath::artifacts::layout
