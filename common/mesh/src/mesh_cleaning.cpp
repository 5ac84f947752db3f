#include "mesh_cleaning.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <unordered_map>

namespace seampath::mesh::detail {

namespace {

// Relative to the squared bbox diagonal, so the test does not depend on the units.
constexpr double kDegenerateArea = 1e-12;

// Welding is by exact position: files that share a corner between triangles write the same
// numbers, so bit equality merges exactly those corners and never two distinct points (a
// tolerance grid would also split equal-looking points that straddle a cell boundary).
struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    auto mix = [](std::uint64_t h, std::uint64_t v) {
      h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      return h;
    };
    return static_cast<std::size_t>(mix(mix(mix(0, k.x), k.y), k.z));
  }
};

PositionKey key_of(const geom::Vec3& p) {
  // Adding +0.0 turns -0.0 into +0.0, the one pair of equal doubles with different bits.
  return {std::bit_cast<std::uint64_t>(p.x() + 0.0), std::bit_cast<std::uint64_t>(p.y() + 0.0),
          std::bit_cast<std::uint64_t>(p.z() + 0.0)};
}

// Replaces mesh.vertices by the welded set and re-indexes the triangles.
void weld(geom::TriangleMesh& mesh) {
  std::unordered_map<PositionKey, int, PositionHash> index_of;
  index_of.reserve(mesh.vertices.size());
  std::vector<int> remap(mesh.vertices.size());
  std::vector<geom::Vec3> welded;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto [it, inserted] = index_of.try_emplace(key_of(mesh.vertices[i]), static_cast<int>(welded.size()));
    if (inserted) welded.push_back(mesh.vertices[i]);
    remap[i] = it->second;
  }
  for (auto& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) tri[k] = remap[static_cast<std::size_t>(tri[k])];
  }
  mesh.vertices = std::move(welded);
}

// Drops vertices no triangle uses (source files may carry extras; dropping triangles leaves
// some), keeping the survivors' order, so that bbox() describes the surface.
void compact(geom::TriangleMesh& mesh) {
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (const auto& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) remap[static_cast<std::size_t>(tri[k])] = 0;
  }
  std::vector<geom::Vec3> kept;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = static_cast<int>(kept.size());
    kept.push_back(mesh.vertices[i]);
  }
  for (auto& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) tri[k] = remap[static_cast<std::size_t>(tri[k])];
  }
  mesh.vertices = std::move(kept);
}

bool repeats_vertex(const Eigen::Vector3i& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

// Keeps the triangles with keep[i]; returns how many went.
template <typename Keep>
std::size_t erase_triangles(geom::TriangleMesh& mesh, Keep keep) {
  std::size_t out = 0;
  const bool with_normals = mesh.face_normals.size() == mesh.triangles.size();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!keep(i)) continue;
    mesh.triangles[out] = mesh.triangles[i];
    if (with_normals) mesh.face_normals[out] = mesh.face_normals[i];
    ++out;
  }
  const std::size_t dropped = mesh.triangles.size() - out;
  mesh.triangles.resize(out);
  if (with_normals) mesh.face_normals.resize(out);
  return dropped;
}

// An edge's key is its two vertex indices, smaller first; sorting all 3T keys and measuring
// runs counts the triangles per edge without a hash map.
void count_edges(const geom::TriangleMesh& mesh, MeshReport& report) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]), b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      keys.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
    }
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) ++report.boundary_edges;
    if (j - i > 2) ++report.non_manifold_edges;
    i = j;
  }
}

}  // namespace

geom::TriangleMesh clean_mesh(geom::TriangleMesh mesh, MeshReport& report) {
  weld(mesh);
  std::size_t dropped = erase_triangles(mesh, [&](std::size_t i) { return !repeats_vertex(mesh.triangles[i]); });
  compact(mesh);

  const double diagonal = mesh.vertices.empty() ? 0.0 : mesh.bbox().extent().norm();
  const double min_twice_area = 2.0 * kDegenerateArea * diagonal * diagonal;
  geom::update_face_normals(mesh);  // zero for triangles without a trustworthy normal
  const std::size_t flat = erase_triangles(mesh, [&](std::size_t i) {
    const auto& t = mesh.triangles[i];
    const auto& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const double twice_area = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a)
                                  .norm();
    return twice_area >= min_twice_area && !mesh.face_normals[i].isZero();
  });
  if (flat > 0) compact(mesh);
  dropped += flat;

  report.vertices = mesh.vertices.size();
  report.triangles = mesh.triangles.size();
  report.dropped_triangles = dropped;
  report.boundary_edges = 0;
  report.non_manifold_edges = 0;
  count_edges(mesh, report);
  return mesh;
}

}  // namespace seampath::mesh::detail
