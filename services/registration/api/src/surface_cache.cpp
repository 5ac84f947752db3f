#include "surface_cache.hpp"

#include <limits>

namespace seampath::registration_api {

SurfaceCache::SurfaceCache(artifacts::ArtifactClient& artifacts, const RegistrationLimits& limits)
    : artifacts_(artifacts), limits_(limits), cache_(std::numeric_limits<std::size_t>::max(), limits.surface_cache) {}

tl::expected<CachedSurface, http::Response> SurfaceCache::get(const artifacts::ArtifactId& id, bool mesh,
                                                              const std::string& pointer) {
  const std::string key = id.str() + (mesh ? "#mesh" : "#cloud");
  if (auto hit = cache_.get(key)) return CachedSurface{std::move(hit), true, 0, 0};
  // Two requests missing the same scan at once both build it; the cache keeps one of them.
  auto read = read_scan_surface(artifacts_, id, mesh, pointer, limits_);
  if (!read) return tl::unexpected(read.error());
  auto entry = std::make_shared<const ScanEntry>(ScanEntry{std::move(read->surface), read->dropped_non_finite});
  cache_.put(key, entry, 1);
  return CachedSurface{std::move(entry), false, read->read_ms, read->build_ms};
}

}  // namespace seampath::registration_api
