#pragma once
// Geometry value types shared by every service (DESIGN.md §2: millimetres, right-handed frames,
// robot base frame = world). Plain structs; the few operations that need care live in types.cpp.

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace seampath::geom {

using Vec3 = Eigen::Vector3d;

// A rigid pose: position plus unit-quaternion rotation. Same meaning as an Isometry3d, but kept
// separately because the JSON form (DESIGN.md §2) is position + quaternion.
struct Pose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  // Precondition: rotation has (near) unit norm; it is re-normalised here only to absorb
  // rounding drift, never to repair bad input (decoders reject non-unit quaternions).
  [[nodiscard]] Eigen::Isometry3d to_isometry() const;
  [[nodiscard]] static Pose from_isometry(const Eigen::Isometry3d& T);
};

// Axis-aligned bounding box. Default-constructed it is empty (min = +inf, max = -inf), so that
// extend() needs no special first case.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  // True when no point has been added (min > max on some axis). A single point is not empty.
  [[nodiscard]] bool empty() const;
  // Inline: it runs per point over scans of a million points.
  void extend(const Vec3& p) { min = min.cwiseMin(p), max = max.cwiseMax(p); }
  void extend(const Aabb& other);
  // Only meaningful when !empty().
  [[nodiscard]] Vec3 center() const { return 0.5 * (min + max); }
  [[nodiscard]] Vec3 extent() const { return max - min; }
};

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise seen from outside
  std::vector<Vec3> face_normals;          // empty, or one per triangle (see compute_face_normals)

  // Box of all vertices (also unreferenced ones); empty for a mesh without vertices.
  [[nodiscard]] Aabb bbox() const;
};

struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;  // empty, or one per point

  [[nodiscard]] bool has_normals() const {
    return !normals.empty() && normals.size() == points.size();
  }
  [[nodiscard]] Aabb bbox() const;
};

// Index of the first triangle that references a vertex outside [0, vertices.size()), if any.
// Mesh loaders call this once so that later code can index without checks.
[[nodiscard]] std::optional<std::size_t> find_invalid_triangle(const TriangleMesh& mesh);

// Unit normal (right-hand rule over v0, v1, v2) of every triangle. Degenerate triangles (collinear
// or coincident corners, or out-of-range indices) get the zero vector, so the result stays
// index-aligned with mesh.triangles and callers can skip them with normal.isZero().
[[nodiscard]] std::vector<Vec3> compute_face_normals(const TriangleMesh& mesh);
void update_face_normals(TriangleMesh& mesh);

// Apply a rigid transform T_b_a to geometry given in frame a, giving it in frame b.
// Points and vertices are fully transformed; normals are directions, so they are only rotated.
void transform_in_place(TriangleMesh& mesh, const Eigen::Isometry3d& T_b_a);
void transform_in_place(PointCloud& cloud, const Eigen::Isometry3d& T_b_a);
[[nodiscard]] TriangleMesh transformed(TriangleMesh mesh, const Eigen::Isometry3d& T_b_a);
[[nodiscard]] PointCloud transformed(PointCloud cloud, const Eigen::Isometry3d& T_b_a);

// Unit quaternion with the same rotation, or nullopt when q has zero or non-finite norm.
// Explicit on purpose: decoders reject non-unit input instead of calling this silently.
[[nodiscard]] std::optional<Eigen::Quaterniond> normalize(const Eigen::Quaterniond& q);
// Same rotation with w >= 0 (q and -q are the same rotation); used by every encoder.
[[nodiscard]] Eigen::Quaterniond canonical_sign(const Eigen::Quaterniond& q);

}  // namespace seampath::geom
