#pragma once
// How compute services read and write artifacts (DESIGN.md §1): against the orchestrator's
// /v1/artifacts API (--artifacts-url) or a local directory (--artifacts-dir) when standalone.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "seampath/artifacts/artifact_id.hpp"
#include "seampath/artifacts/error.hpp"

namespace seampath::artifacts {

struct StoredArtifact {
  ArtifactId id;
  std::uint64_t size = 0;
  std::string media_type;
};

struct Blob {
  std::string bytes;
  std::string media_type;
};

class ArtifactClient {
 public:
  virtual ~ArtifactClient() = default;
  virtual Result<StoredArtifact> put(std::string_view bytes, std::string media_type) = 0;
  virtual Result<Blob> get(const ArtifactId& id) = 0;
};

// "http://host:port" of the orchestrator; a non-empty bearer token is sent with every request
// (the orchestrator's artifact routes need one when it has tokens configured).
Result<std::unique_ptr<ArtifactClient>> connect_artifacts_url(std::string_view url, std::string bearer_token = {});
// A directory laid out like the orchestrator's blob store, media types beside the blobs.
Result<std::unique_ptr<ArtifactClient>> open_artifacts_dir(const std::filesystem::path& dir);

}  // namespace seampath::artifacts
