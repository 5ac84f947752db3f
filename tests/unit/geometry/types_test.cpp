// Expectations are worked out by hand from the inputs, not by re-running the code under test.
#include "seampath/geometry/types.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace seampath::geom {
namespace {

constexpr double kTight = 1e-12;

void expect_near(const Vec3& actual, const Vec3& expected, double tol = kTight) {
  EXPECT_NEAR((actual - expected).cwiseAbs().maxCoeff(), 0.0, tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

Eigen::Quaterniond rot_z(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
}

TEST(Aabb, DefaultIsEmptyAndOnePointIsNot) {
  Aabb box;
  EXPECT_TRUE(box.empty());
  box.extend(Vec3(1, 2, 3));
  EXPECT_FALSE(box.empty());
  expect_near(box.min, Vec3(1, 2, 3));
  expect_near(box.max, Vec3(1, 2, 3));
  expect_near(box.extent(), Vec3::Zero());
}

TEST(Aabb, ExtendByBoxIgnoresEmptyBox) {
  Aabb a;
  a.extend(Vec3(0, 0, 0));
  a.extend(Aabb{});
  expect_near(a.max, Vec3::Zero());
  Aabb b;
  b.extend(Vec3(-1, 5, 2));
  a.extend(b);
  expect_near(a.min, Vec3(-1, 0, 0));
  expect_near(a.max, Vec3(0, 5, 2));
  expect_near(a.center(), Vec3(-0.5, 2.5, 1));
}

TEST(TriangleMesh, BboxOfKnownMesh) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 20, 0}, {0, 0, -5}, {3, -4, 7}};
  mesh.triangles = {{0, 1, 2}, {0, 3, 4}};
  const Aabb box = mesh.bbox();
  expect_near(box.min, Vec3(0, -4, -5));
  expect_near(box.max, Vec3(10, 20, 7));
}

TEST(TriangleMesh, EmptyMeshHasEmptyBox) { EXPECT_TRUE(TriangleMesh{}.bbox().empty()); }

TEST(FaceNormals, KnownTriangles) {
  TriangleMesh mesh;
  // Triangle 0: counter-clockwise in the xy plane seen from +z -> normal +z.
  // Triangle 1: in the plane x + y + z = 1 -> normal (1,1,1)/sqrt(3).
  // Triangle 2: reversed winding of 0 -> normal -z.
  mesh.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 1, 2}, {3, 4, 5}, {0, 2, 1}};
  const auto n = compute_face_normals(mesh);
  ASSERT_EQ(n.size(), 3u);
  expect_near(n[0], Vec3(0, 0, 1));
  expect_near(n[1], Vec3(1, 1, 1) / std::sqrt(3.0));
  expect_near(n[2], Vec3(0, 0, -1));
}

TEST(FaceNormals, DegenerateAndInvalidTrianglesGetZero) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2},   // collinear
                    {0, 0, 3},   // coincident corners
                    {0, 3, 9},   // index out of range
                    {0, 3, 4}};  // fine
  update_face_normals(mesh);
  ASSERT_EQ(mesh.face_normals.size(), 4u);
  EXPECT_TRUE(mesh.face_normals[0].isZero(0.0));
  EXPECT_TRUE(mesh.face_normals[1].isZero(0.0));
  EXPECT_TRUE(mesh.face_normals[2].isZero(0.0));
  expect_near(mesh.face_normals[3], Vec3(0, 0, 1));
  ASSERT_TRUE(find_invalid_triangle(mesh).has_value());
  EXPECT_EQ(*find_invalid_triangle(mesh), 2u);
}

TEST(FaceNormals, ValidMeshHasNoInvalidTriangle) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_FALSE(find_invalid_triangle(mesh).has_value());
  mesh.triangles.push_back({0, -1, 2});
  EXPECT_EQ(find_invalid_triangle(mesh), std::optional<std::size_t>(1));
}

TEST(Pose, IsometryRoundTrip) {
  const Pose pose{Vec3(10, -20, 30), Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5)};
  const Eigen::Isometry3d T = pose.to_isometry();
  // From the quaternion-to-matrix formula with (w,x,y,z) = (0.5,0.5,-0.5,0.5), by hand.
  Eigen::Matrix3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  EXPECT_NEAR((T.linear() - R).cwiseAbs().maxCoeff(), 0.0, kTight);
  expect_near(T.translation(), Vec3(10, -20, 30));
  const Pose back = Pose::from_isometry(T);
  expect_near(back.position, pose.position);
  EXPECT_NEAR(std::abs(back.rotation.dot(pose.rotation)), 1.0, kTight);
}

TEST(Quaternion, NormalizeAndCanonicalSign) {
  const auto unit = normalize(Eigen::Quaterniond(0, 0, 0, 2));
  ASSERT_TRUE(unit.has_value());
  EXPECT_DOUBLE_EQ(unit->z(), 1.0);
  EXPECT_DOUBLE_EQ(unit->norm(), 1.0);
  EXPECT_FALSE(normalize(Eigen::Quaterniond(0, 0, 0, 0)).has_value());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(normalize(Eigen::Quaterniond(inf, 0, 0, 0)).has_value());

  const Eigen::Quaterniond c = canonical_sign(Eigen::Quaterniond(-0.6, 0.8, 0, 0));
  EXPECT_DOUBLE_EQ(c.w(), 0.6);
  EXPECT_DOUBLE_EQ(c.x(), -0.8);
  const Eigen::Quaterniond same = canonical_sign(Eigen::Quaterniond(0.6, 0, 0.8, 0));
  EXPECT_DOUBLE_EQ(same.y(), 0.8);
}

TEST(Transform, CloudNormalsAreRotatedButNotTranslated) {
  PointCloud cloud;
  cloud.points = {{1, 0, 0}, {0, 2, 0}};
  cloud.normals = {{1, 0, 0}, {0, 0, 1}};
  ASSERT_TRUE(cloud.has_normals());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rot_z(std::numbers::pi / 2).toRotationMatrix();  // x -> y, y -> -x
  T.translation() = Vec3(100, 200, 300);

  const PointCloud out = transformed(cloud, T);
  expect_near(out.points[0], Vec3(100, 201, 300));
  expect_near(out.points[1], Vec3(98, 200, 300));
  expect_near(out.normals[0], Vec3(0, 1, 0));
  expect_near(out.normals[1], Vec3(0, 0, 1));
  expect_near(cloud.points[0], Vec3(1, 0, 0));  // the input copy is untouched
}

TEST(Transform, CloudWithoutNormalsStaysWithout) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  EXPECT_FALSE(cloud.has_normals());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(1, 1, 1);
  transform_in_place(cloud, T);
  EXPECT_TRUE(cloud.normals.empty());
  expect_near(cloud.points[0], Vec3(2, 3, 4));
}

TEST(Transform, MeshVerticesMoveAndFaceNormalsRotate) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  update_face_normals(mesh);  // +z
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()).toRotationMatrix();  // z -> -y
  T.translation() = Vec3(0, 0, 5);
  const TriangleMesh out = transformed(mesh, T);
  expect_near(out.vertices[2], Vec3(0, 0, 6));  // y -> z, plus the shift
  expect_near(out.face_normals[0], Vec3(0, -1, 0));
  // Recomputing from the moved vertices agrees with the rotated normal.
  expect_near(compute_face_normals(out)[0], Vec3(0, -1, 0));
  const Aabb box = out.bbox();
  expect_near(box.min, Vec3(0, 0, 5));
  expect_near(box.max, Vec3(1, 0, 6));
}

}  // namespace
}  // namespace seampath::geom
