#pragma once
// What the orchestrator knows about a stored artifact (the body of POST /v1/artifacts).

#include <cstdint>
#include <string>

#include "seampath/artifacts/artifact_id.hpp"

namespace seampath::orchestrator {

struct ArtifactInfo {
  artifacts::ArtifactId id;
  std::uint64_t size;
  std::string media_type;  // as sent by the first upload of these bytes
  std::string created_at;  // ISO-8601 UTC of the first upload, see timestamp.hpp
};

}  // namespace seampath::orchestrator
