#pragma once
// Loaded meshes with their Embree scene, by mesh id, in a bounded LRU cache; a miss loads the
// artifact again (the mesh id names the artifact and the load options).
#include <memory>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/artifacts/lru_cache.hpp"
#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/raycast/ray_scene.hpp"
#include "seampath/cad_api/routes.hpp"
#include "seampath/http/message.hpp"

namespace seampath::cad_api {

struct MeshKey {
  artifacts::ArtifactId artifact;
  geom::Units units = geom::Units::mm;
  std::string format;  // empty: detected
  // The nominal placement of a library part in the cell (base ← model), stored as a JSON pose
  // artifact so that the id stays stateless: any instance can rebuild the placed mesh from it.
  std::optional<artifacts::ArtifactId> placement;
  std::string id() const;  // "<artifact hex>-<units>[-<format>][-at-<placement hex>]"
};
std::optional<MeshKey> parse_mesh_id(std::string_view id);

struct CachedMesh {
  MeshKey key;
  mesh::LoadedMesh loaded;
  std::unique_ptr<raycast::RayScene> scene;
};

class MeshCache {
 public:
  MeshCache(artifacts::ArtifactClient& artifacts, const CadLimits& limits);
  // Errors come back as the problem response to send.
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> get(const MeshKey& key);
  // Loads bytes the caller already has (the raw-body upload), caching under the key.
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> put(const MeshKey& key, std::string_view bytes);

 private:
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> build(const MeshKey& key, std::string_view bytes) const;
  // The pose stored in a placement artifact (base ← model).
  tl::expected<Eigen::Isometry3d, http::Response> placement_of(const artifacts::ArtifactId& id) const;
  artifacts::ArtifactClient& artifacts_;
  CadLimits limits_;
  artifacts::LruCache<std::string, CachedMesh> cache_;
};

}  // namespace seampath::cad_api
