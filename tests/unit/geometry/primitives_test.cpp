// Box meshes and mesh merging, against geometry worked out by hand.
#include "seampath/geometry/primitives.hpp"

#include <gtest/gtest.h>

namespace {

using namespace seampath::geom;

TEST(Primitives, BoxHasOutwardNormalsAndItsCorners) {
  const TriangleMesh m = box_mesh({1, 2, 3}, {4, 6, 8});
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  const Aabb b = m.bbox();
  EXPECT_EQ(b.min, Vec3(1, 2, 3));
  EXPECT_EQ(b.max, Vec3(4, 6, 8));
  // Every face normal is a unit axis pointing away from the centre (2.5, 4, 5.5), and the six
  // faces have areas 2·(3·4 + 4·5 + 3·5) = 94 in all.
  const Vec3 centre(2.5, 4, 5.5);
  double area = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 a = m.vertices[t[0]], e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
    area += 0.5 * e1.cross(e2).norm();
    EXPECT_NEAR(m.face_normals[i].norm(), 1, 1e-12);
    EXPECT_GT(m.face_normals[i].dot(a - centre), 0) << "triangle " << i;
  }
  EXPECT_NEAR(area, 94, 1e-12);
}

TEST(Primitives, MergedShiftsIndicesAndKeepsNormals) {
  const TriangleMesh a = box_mesh({0, 0, 0}, {1, 1, 1}), b = box_mesh({5, 0, 0}, {6, 1, 1});
  const TriangleMesh m = merged(a, b);
  ASSERT_EQ(m.vertices.size(), 16u);
  ASSERT_EQ(m.triangles.size(), 24u);
  ASSERT_EQ(m.face_normals.size(), 24u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m.triangles[12][k], b.triangles[0][k] + 8);
  EXPECT_EQ(m.vertices[m.triangles[12][0]], b.vertices[b.triangles[0][0]]);
  EXPECT_EQ(m.bbox().max, Vec3(6, 1, 1));
}

}  // namespace
