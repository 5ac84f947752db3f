#include "mesh_cache.hpp"


#include <nlohmann/json.hpp>

#include "cad_problems.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/cad/picking.hpp"
#include "seampath/cloud/cloud_io.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::cad_api {

std::string MeshKey::id() const {
  std::string out = artifact.hex();
  out += '-';
  out += geom::to_string(units);
  if (!format.empty()) {
    out += '-';
    out += format;
  }
  if (placement) {
    out += "-at-";
    out += placement->hex();
  }
  return out;
}

std::optional<MeshKey> parse_mesh_id(std::string_view id) {
  if (id.size() < 66 || id[64] != '-') return std::nullopt;
  auto artifact = artifacts::ArtifactId::from_hex(id.substr(0, 64));
  if (!artifact) return std::nullopt;
  std::string_view rest = id.substr(65);
  std::optional<artifacts::ArtifactId> placement;
  constexpr std::size_t kAt = 4 + 64;  // "-at-" + hex
  if (rest.size() > kAt && rest.substr(rest.size() - kAt, 4) == "-at-") {
    auto hex = artifacts::ArtifactId::from_hex(rest.substr(rest.size() - 64));
    if (!hex) return std::nullopt;
    placement = *hex;
    rest.remove_suffix(kAt);
  }
  const std::size_t dash = rest.find('-');
  auto units = geom::parse_units(rest.substr(0, dash));
  if (!units) return std::nullopt;
  MeshKey key{*artifact, *units, {}, placement};
  if (dash != std::string_view::npos) {
    key.format = std::string(rest.substr(dash + 1));
    if (!mesh::is_mesh_format(key.format)) return std::nullopt;
  }
  return key;
}

MeshCache::MeshCache(artifacts::ArtifactClient& artifacts, const CadLimits& limits)
    : artifacts_(artifacts), limits_(limits), cache_(limits.cache_bytes, limits.cache_entries) {}

tl::expected<std::shared_ptr<const CachedMesh>, http::Response> MeshCache::build(const MeshKey& key,
                                                                                 std::string_view bytes) const {
  mesh::LoadOptions options{key.format, key.units, limits_.max_triangles};
  auto loaded = mesh::load_mesh(bytes, options);
  if (!loaded) return tl::make_unexpected(problem_for(loaded.error()));
  if (key.placement) {
    auto pose = placement_of(*key.placement);
    if (!pose) return tl::make_unexpected(pose.error());
    loaded->mesh = geom::transformed(std::move(loaded->mesh), *pose);
  }
  auto mesh = std::shared_ptr<CachedMesh>(new CachedMesh{key, std::move(*loaded), nullptr, {}, nullptr});
  mesh->scene = std::make_unique<raycast::RayScene>(mesh->loaded.mesh);
  return std::shared_ptr<const CachedMesh>(std::move(mesh));
}

tl::expected<Eigen::Isometry3d, http::Response> MeshCache::placement_of(const artifacts::ArtifactId& id) const {
  auto blob = artifacts_.get(id);
  if (!blob) return tl::make_unexpected(artifacts::problem_for(blob.error()));
  const auto j = nlohmann::json::parse(blob->bytes, nullptr, false);
  auto pose = geom::decode_pose_isometry(j, "/pose");
  if (!pose) return tl::make_unexpected(http::field_problem(pose.error().pointer, "placement " + id.str() + ": " + pose.error().message));
  return *pose;
}

namespace {
// Vertices, indices, normals and Embree's BVH: about 150 bytes per triangle; a point surface's
// points and k-d tree about 64 bytes per point.
std::size_t cost_of(const CachedMesh& m, std::size_t points = 0) {
  return 150 * m.loaded.mesh.triangles.size() + 64 * points + 1024;
}
}  // namespace

tl::expected<std::shared_ptr<const PointSurface>, http::Response> MeshCache::points_of(
    const std::shared_ptr<const CachedMesh>& mesh) {
  std::shared_ptr<const PointSurface> built;
  {
    std::lock_guard lock(mesh->points_mutex);  // one build per entry; other meshes are not held up
    if (mesh->points) return mesh->points;
    std::vector<geom::Vec3> points = mesh->loaded.mesh.vertices;
    std::vector<geom::Vec3> normals;  // the file's own per-point normals, when it has them
    auto blob = artifacts_.get(mesh->key.artifact);
    if (!blob) return tl::make_unexpected(artifacts::problem_for(blob.error()));
    if (cloud::detect_format(blob->bytes) == cloud::CloudFormat::ply) {
      // assimp keeps only the vertices its faces use: read the vertex element itself.
      auto read = cloud::read_cloud(blob->bytes, cloud::CloudFormat::ply, geom::mm_per_unit(mesh->key.units));
      if (read && read->cloud.points.size() >= points.size()) {
        if (read->cloud.has_normals()) normals = std::move(read->cloud.normals);
        points = std::move(read->cloud.points);
        if (mesh->key.placement) {
          auto pose = placement_of(*mesh->key.placement);
          if (!pose) return tl::make_unexpected(pose.error());
          for (auto& p : points) p = *pose * p;
          for (auto& n : normals) n = pose->linear() * n;
        }
      }
    }
    if (points.size() > limits_.max_triangles) {
      const std::string message = std::to_string(points.size()) + " points exceed the limit of " +
                                  std::to_string(limits_.max_triangles) + " (--max-triangles) for picking on points";
      return tl::make_unexpected(http::problem_response(413, message));
    }
    geom::Aabb bounds;
    for (const auto& p : points) bounds.extend(p);
    const std::size_t n = points.size();
    // A stripe scan's mesh carries its points' grid normals: those, not its triangles' (a
    // triangle between two stripes can span two faces).
    const bool own_normals = normals.size() == n;
    built = std::make_shared<const PointSurface>(
        PointSurface{own_normals ? cloud::PointProbe(std::move(points), std::move(normals))
                                 : cad::scan_probe(*mesh->scene, mesh->loaded.mesh, std::move(points)),
                     bounds, n});
    mesh->points = built;
  }
  // The same entry again, now with the points in its cost (evicting others if need be).
  if (cache_.get(mesh->key.id()) == mesh) cache_.put(mesh->key.id(), mesh, cost_of(*mesh, built->points));
  return built;
}

tl::expected<std::shared_ptr<const CachedMesh>, http::Response> MeshCache::put(const MeshKey& key,
                                                                               std::string_view bytes) {
  return cache_.get_or_load(key.id(), [&]() -> tl::expected<std::pair<std::shared_ptr<const CachedMesh>, std::size_t>, http::Response> {
    auto mesh = build(key, bytes);
    if (!mesh) return tl::make_unexpected(mesh.error());
    return std::make_pair(*mesh, cost_of(**mesh));
  });
}

tl::expected<std::shared_ptr<const CachedMesh>, http::Response> MeshCache::get(const MeshKey& key) {
  return cache_.get_or_load(key.id(), [&]() -> tl::expected<std::pair<std::shared_ptr<const CachedMesh>, std::size_t>, http::Response> {
    auto blob = artifacts_.get(key.artifact);
    if (!blob) return tl::make_unexpected(artifacts::problem_for(blob.error()));
    if (blob->bytes.size() > limits_.max_mesh_bytes) {
      return tl::make_unexpected(artifacts::problem_for({artifacts::ErrorCode::too_large, "the mesh artifact exceeds --max-mesh-bytes"}));
    }
    auto mesh = build(key, blob->bytes);
    if (!mesh) return tl::make_unexpected(mesh.error());
    return std::make_pair(*mesh, cost_of(**mesh));
  });
}

}  // namespace seampath::cad_api
