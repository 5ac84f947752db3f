#pragma once
// Built scan surfaces (k-d tree, lazily computed local planes, Embree scene of a mesh) by scan
// artifact id, in an LRU bounded by entry count (--surface-cache): building one costs far more
// than a request's ICP on a cached one, and the orchestrator verifies several jobs on one scan.
#include <memory>
#include <string>

#include <tl/expected.hpp>

#include "artifact_inputs.hpp"
#include "seampath/artifacts/lru_cache.hpp"

namespace seampath::registration_api {

// What the cache keeps per scan: the surface, and what reading the scan dropped.
struct ScanEntry {
  registration::ScanSurface surface;
  std::size_t dropped_non_finite = 0;
};

struct CachedSurface {
  std::shared_ptr<const ScanEntry> entry;
  bool cached = false;  // came from the cache (read_ms, build_ms 0)
  double read_ms = 0, build_ms = 0;
  const registration::ScanSurface& surface() const { return entry->surface; }
};

class SurfaceCache {
 public:
  SurfaceCache(artifacts::ArtifactClient& artifacts, const RegistrationLimits& limits);
  // The same artifact read as a cloud and as a mesh gives two surfaces, cached apart.
  tl::expected<CachedSurface, http::Response> get(const artifacts::ArtifactId& id, bool mesh, const std::string& pointer);

 private:
  artifacts::ArtifactClient& artifacts_;
  RegistrationLimits limits_;
  artifacts::LruCache<std::string, ScanEntry> cache_;
};

}  // namespace seampath::registration_api
