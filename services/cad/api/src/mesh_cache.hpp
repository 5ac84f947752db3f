#pragma once
// Loaded meshes with their Embree scene, by mesh id, in a bounded LRU cache; a miss loads the
// artifact again (the mesh id names the artifact and the load options).
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/artifacts/lru_cache.hpp"
#include "seampath/cloud/line_probe.hpp"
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

// Picking on points (surface "points", online mode on a scan): the file's vertices, those no
// triangle uses included (a stripe scan's mesh leaves the points at a seam's corner without
// triangles, and loading drops such vertices), each with the normal of its closest triangle,
// in a k-d tree for cad::pick_on_points.
struct PointSurface {
  cloud::PointProbe probe;
  geom::Aabb bounds;  // of the points: p1 lies on it grown by the clearance
  std::size_t points = 0;
};

struct CachedMesh {
  MeshKey key;
  mesh::LoadedMesh loaded;
  std::unique_ptr<raycast::RayScene> scene;
  // Built on the first points pick (MeshCache::points_of) and kept with the mesh from then on.
  mutable std::mutex points_mutex;
  mutable std::shared_ptr<const PointSurface> points;
};

class MeshCache {
 public:
  MeshCache(artifacts::ArtifactClient& artifacts, const CadLimits& limits);
  // Errors come back as the problem response to send.
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> get(const MeshKey& key);
  // Loads bytes the caller already has (the raw-body upload), caching under the key.
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> put(const MeshKey& key, std::string_view bytes);
  // The mesh's points for picking on them, built once per cache entry: a PLY's vertex element
  // as the file has it (units and placement applied), any other format's loaded vertices. More
  // points than --max-triangles is a 413. The entry's cost then counts them too.
  tl::expected<std::shared_ptr<const PointSurface>, http::Response> points_of(const std::shared_ptr<const CachedMesh>& mesh);

 private:
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> build(const MeshKey& key, std::string_view bytes) const;
  // The pose stored in a placement artifact (base ← model).
  tl::expected<Eigen::Isometry3d, http::Response> placement_of(const artifacts::ArtifactId& id) const;
  artifacts::ArtifactClient& artifacts_;
  CadLimits limits_;
  artifacts::LruCache<std::string, CachedMesh> cache_;
};

}  // namespace seampath::cad_api
