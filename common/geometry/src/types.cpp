#include "seampath/geometry/types.hpp"

#include <cmath>

namespace seampath::geom {

namespace {

// Corners whose edges are parallel to this relative precision give no trustworthy normal:
// |e1 x e2| = |e1| |e2| sin(angle), and a sine near double rounding is collinearity.
constexpr double kDegenerateSine = 1e-12;

Aabb bbox_of(const std::vector<Vec3>& points) {
  Aabb box;
  for (const auto& p : points) box.extend(p);
  return box;
}

bool in_range(const Eigen::Vector3i& tri, std::size_t vertex_count) {
  for (int k = 0; k < 3; ++k) {
    if (tri[k] < 0 || static_cast<std::size_t>(tri[k]) >= vertex_count) return false;
  }
  return true;
}

void transform_points(std::vector<Vec3>& points, const Eigen::Isometry3d& T) {
  for (auto& p : points) p = T * p;
}

// Directions only see the rotation; T is rigid, so no inverse-transpose is needed.
void rotate_directions(std::vector<Vec3>& directions, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  for (auto& d : directions) d = R * d;
}

}  // namespace

Eigen::Isometry3d Pose::to_isometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = position;
  return T;
}

Pose Pose::from_isometry(const Eigen::Isometry3d& T) {
  return Pose{T.translation(), Eigen::Quaterniond(T.linear()).normalized()};
}

bool Aabb::empty() const { return (min.array() > max.array()).any(); }

void Aabb::extend(const Aabb& other) {
  if (other.empty()) return;
  extend(other.min);
  extend(other.max);
}

Aabb TriangleMesh::bbox() const { return bbox_of(vertices); }

Aabb PointCloud::bbox() const { return bbox_of(points); }

std::optional<std::size_t> find_invalid_triangle(const TriangleMesh& mesh) {
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!in_range(mesh.triangles[i], mesh.vertices.size())) return i;
  }
  return std::nullopt;
}

std::vector<Vec3> compute_face_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals;
  normals.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    if (!in_range(tri, mesh.vertices.size())) {
      normals.push_back(Vec3::Zero());
      continue;
    }
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Vec3 e1 = mesh.vertices[static_cast<std::size_t>(tri[1])] - a;
    const Vec3 e2 = mesh.vertices[static_cast<std::size_t>(tri[2])] - a;
    const Vec3 n = e1.cross(e2);
    const double len = n.norm();
    const bool degenerate = !(len > kDegenerateSine * e1.norm() * e2.norm()) || !std::isfinite(len);
    normals.push_back(degenerate ? Vec3::Zero() : Vec3(n / len));
  }
  return normals;
}

void update_face_normals(TriangleMesh& mesh) { mesh.face_normals = compute_face_normals(mesh); }

void transform_in_place(TriangleMesh& mesh, const Eigen::Isometry3d& T_b_a) {
  transform_points(mesh.vertices, T_b_a);
  rotate_directions(mesh.face_normals, T_b_a);
}

void transform_in_place(PointCloud& cloud, const Eigen::Isometry3d& T_b_a) {
  transform_points(cloud.points, T_b_a);
  rotate_directions(cloud.normals, T_b_a);
}

TriangleMesh transformed(TriangleMesh mesh, const Eigen::Isometry3d& T_b_a) {
  transform_in_place(mesh, T_b_a);
  return mesh;
}

PointCloud transformed(PointCloud cloud, const Eigen::Isometry3d& T_b_a) {
  transform_in_place(cloud, T_b_a);
  return cloud;
}

std::optional<Eigen::Quaterniond> normalize(const Eigen::Quaterniond& q) {
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return std::nullopt;
  return Eigen::Quaterniond(q.coeffs() / n);
}

Eigen::Quaterniond canonical_sign(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

}  // namespace seampath::geom
