// pick(), ray_box_interval() and unproject() on geometry whose answers are known by hand.
#include "seampath/cad/picking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace {

using seampath::cad::PinholeCamera;
using seampath::cad::Pick;
using seampath::raycast::Ray;
using seampath::raycast::RayScene;
using seampath::geom::Aabb;
using seampath::geom::TriangleMesh;
using seampath::geom::Vec3;

constexpr double kTol = 1e-9;

#define EXPECT_VEC_NEAR(a, b, tol) EXPECT_LT(((a) - (b)).norm(), tol) << (a).transpose() << " vs " << (b).transpose()

// The unit cube [0,1]³, vertex i = (i&1, i>>1&1, i>>2&1), two triangles per face,
// counter-clockwise seen from outside. Order: z=0, z=1, x=0, x=1, y=0, y=1.
TriangleMesh unit_cube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 4, 6}, {0, 6, 2},
                 {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3}};
  return m;
}

Pick pick_one(const RayScene& scene, const TriangleMesh& mesh, const Ray& ray) {
  return seampath::cad::pick(scene, mesh, std::span<const Ray>(&ray, 1)).front();
}

TEST(Picking, CubeFromAbove) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  // Through the centre of the top face, i.e. exactly on the diagonal shared by triangles 2 and 3.
  const Pick p = pick_one(scene, cube, Ray{{0.5, 0.5, 5}, {0, 0, -1}});
  ASSERT_TRUE(p.hit);
  // A hit on an outer face: p1 is the entry into the box grown by the 10 mm clearance (z = 11),
  // so u = p2 − p1 = (0, 0, −10) runs along the ray.
  EXPECT_VEC_NEAR(p.p1, Vec3(0.5, 0.5, 11), kTol);
  EXPECT_VEC_NEAR(p.p2, Vec3(0.5, 0.5, 1), kTol);
  EXPECT_TRUE(p.triangle == 2 || p.triangle == 3) << p.triangle;
  EXPECT_VEC_NEAR(p.normal, Vec3(0, 0, 1), kTol);  // computed: cube has no face_normals
  EXPECT_NEAR(p.distance, 4.0, kTol);
}

TEST(Picking, CubeFromTheSide) {
  TriangleMesh cube = unit_cube();
  cube.face_normals = seampath::geom::compute_face_normals(cube);  // given normals are used
  const RayScene scene(cube);
  const Pick p = pick_one(scene, cube, Ray{{-3, 0.25, 0.5}, {1, 0, 0}});
  ASSERT_TRUE(p.hit);
  EXPECT_VEC_NEAR(p.p1, Vec3(-10, 0.25, 0.5), kTol);  // behind the ray's origin (x = −3): p1 keeps the clearance
  EXPECT_VEC_NEAR(p.p2, Vec3(0, 0.25, 0.5), kTol);
  EXPECT_EQ(p.triangle, 4u);  // z > y on the face x = 0: the half with corner (0,0,1)
  EXPECT_VEC_NEAR(p.normal, Vec3(-1, 0, 0), kTol);
  EXPECT_NEAR(p.distance, 3.0, kTol);
  // The barycentrics reproduce p2.
  const auto& t = cube.triangles[p.triangle];
  const Vec3 q = (1 - p.u - p.v) * cube.vertices[t[0]] + p.u * cube.vertices[t[1]] + p.v * cube.vertices[t[2]];
  EXPECT_VEC_NEAR(q, p.p2, kTol);
}

TEST(Picking, MissesAndRaysStartingInside) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  EXPECT_FALSE(pick_one(scene, cube, Ray{{2, 2, 5}, {0, 0, -1}}).hit);     // misses the box
  EXPECT_FALSE(pick_one(scene, cube, Ray{{0.5, 0.5, 5}, {0, 0, 1}}).hit);  // box behind the ray
  EXPECT_FALSE(pick_one(scene, cube, Ray{{-1, -1, 5}, {1, 1, 0}}).hit);    // passes above the box
  // From inside: p2 is the wall ahead (the cube's inside faces count); p1 is still where the line
  // enters the grown box, above the cube (z = 1 + 10), not the origin.
  const Pick inside = pick_one(scene, cube, Ray{{0.5, 0.25, 0.5}, {0, 0, -1}});
  ASSERT_TRUE(inside.hit);
  EXPECT_VEC_NEAR(inside.p1, Vec3(0.5, 0.25, 11), kTol);
  EXPECT_VEC_NEAR(inside.p2, Vec3(0.5, 0.25, 0), kTol);
}

TEST(Picking, ClearanceIsConfigurableAndHoldsForObliqueRays) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  // 45° onto the top face at (0.5, 0.5, 1): back along the ray the line leaves the box grown by
  // c through its top (z = 1 + c) first, at x = 0.5 − c (still inside x ≥ −c), so |u| = c·√2.
  const Ray oblique{{-1.5, 0.5, 3}, {1, 0, -1}};
  for (const double c : {0.25, 10.0}) {
    const Pick p = seampath::cad::pick(scene, cube, std::span<const Ray>(&oblique, 1), 1, c).front();
    ASSERT_TRUE(p.hit);
    EXPECT_VEC_NEAR(p.p2, Vec3(0.5, 0.5, 1), kTol);
    EXPECT_VEC_NEAR(p.p1, Vec3(0.5 - c, 0.5, 1 + c), kTol);
    EXPECT_NEAR((p.p2 - p.p1).norm(), c * std::sqrt(2.0), kTol);
  }
  const Ray down{{0.5, 0.5, 5}, {0, 0, -1}};
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_THROW(seampath::cad::pick(scene, cube, std::span<const Ray>(&down, 1), 1, bad), std::invalid_argument);
}

TEST(Picking, EmptyBatchAndMismatchedMesh) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  EXPECT_TRUE(seampath::cad::pick(scene, cube, std::span<const Ray>{}).empty());
  EXPECT_EQ(scene.bounds().max, Vec3(1, 1, 1));
  EXPECT_EQ(scene.triangle_count(), 12u);
  TriangleMesh other = cube;
  other.triangles.pop_back();
  const Ray ray{{0.5, 0.5, 5}, {0, 0, -1}};
  EXPECT_THROW(seampath::cad::pick(scene, other, std::span<const Ray>(&ray, 1)), std::invalid_argument);
}

TEST(Picking, NonUnitDirectionGivesTheSamePointAndHalfT) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  const Pick unit = pick_one(scene, cube, Ray{{0.3, 0.6, 5}, {0, 0, -1}});
  const Pick twice = pick_one(scene, cube, Ray{{0.3, 0.6, 5}, {0, 0, -2}});
  ASSERT_TRUE(unit.hit && twice.hit);
  EXPECT_VEC_NEAR(twice.p2, unit.p2, kTol);
  EXPECT_VEC_NEAR(twice.p1, Vec3(0.3, 0.6, 11), kTol);
  EXPECT_NEAR(twice.distance, 4.0, kTol);  // a distance, not a t
  EXPECT_NEAR(scene.intersect(Ray{{0.3, 0.6, 5}, {0, 0, -2}}).t, 2.0, kTol);
  EXPECT_NEAR(scene.intersect(Ray{{0.3, 0.6, 5}, {0, 0, -1}}).t, 4.0, kTol);
}

TEST(Picking, TiltedPlaneIsHitExactly) {
  // z = x·tan 30° over [-1000, 1000]² mm: two triangles; the bbox is given by the corners.
  const double k = std::tan(std::numbers::pi / 6), L = 1000;
  TriangleMesh plane;
  plane.vertices = {{-L, -L, -L * k}, {L, -L, L * k}, {L, L, L * k}, {-L, L, -L * k}};
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  const RayScene scene(plane);
  for (const auto& [x0, y0] : {std::pair{123.456, -78.9}, {-999.1, 0.37}, {0.1, 0.2}, {500.0, 500.0}}) {
    const Pick p = pick_one(scene, plane, Ray{{x0, y0, 2000}, {0, 0, -1}});
    ASSERT_TRUE(p.hit);
    EXPECT_VEC_NEAR(p.p2, Vec3(x0, y0, x0 * k), kTol);
    EXPECT_VEC_NEAR(p.p1, Vec3(x0, y0, L * k + 10), kTol);  // top face of the bbox, grown by 10 mm
    EXPECT_VEC_NEAR(p.normal, Vec3(-std::sin(std::numbers::pi / 6), 0, std::cos(std::numbers::pi / 6)), kTol);
  }
}

TEST(RayBoxInterval, SlabsWithZeroDirectionComponents) {
  Aabb box;
  box.extend(Vec3(0, 0, 0));
  box.extend(Vec3(1, 2, 3));
  auto i = seampath::cad::ray_box_interval(Ray{{-1, 1, 1}, {1, 0, 0}}, box);
  ASSERT_TRUE(i);
  EXPECT_DOUBLE_EQ(i->first, 1);
  EXPECT_DOUBLE_EQ(i->second, 2);
  // Origin exactly on a face plane with a zero component: (min − o)/0 would be NaN.
  i = seampath::cad::ray_box_interval(Ray{{0, 1, -1}, {0, 0, 2}}, box);
  ASSERT_TRUE(i);
  EXPECT_DOUBLE_EQ(i->first, 0.5);
  EXPECT_DOUBLE_EQ(i->second, 2);
  // Inside: clamped to t = 0.
  i = seampath::cad::ray_box_interval(Ray{{0.5, 1, 1}, {0, 0, -1}}, box);
  ASSERT_TRUE(i);
  EXPECT_DOUBLE_EQ(i->first, 0);
  EXPECT_DOUBLE_EQ(i->second, 1);
  EXPECT_FALSE(seampath::cad::ray_box_interval(Ray{{1.5, 1, -1}, {0, 0, 1}}, box));  // outside slab
  EXPECT_FALSE(seampath::cad::ray_box_interval(Ray{{0.5, 1, 5}, {0, 0, 1}}, box));   // behind
  EXPECT_FALSE(seampath::cad::ray_box_interval(Ray{{0, 0, 0}, {1, 1, 1}}, Aabb{}));  // empty box
  // Grazing the edge x = 0, y = 2 still enters (the interval is a single point).
  i = seampath::cad::ray_box_interval(Ray{{-1, 1, 1}, {1, 1, 0}}, box);
  ASSERT_TRUE(i);
  EXPECT_DOUBLE_EQ(i->first, 1);
  EXPECT_DOUBLE_EQ(i->second, 1);
}

TEST(Unproject, PrincipalPointLooksAlongTheCameraZAxis) {
  PinholeCamera cam;
  cam.pose.position = Vec3(100, -20, 300);
  cam.pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, -0.5).normalized()));
  cam.fx = 800;
  cam.fy = 780;
  cam.cx = 320.5;
  cam.cy = 240.25;
  const Eigen::Matrix3d R = cam.pose.rotation.toRotationMatrix();
  const Ray centre = seampath::cad::unproject(cam, cam.cx, cam.cy);
  EXPECT_VEC_NEAR(centre.origin, cam.pose.position, kTol);
  EXPECT_VEC_NEAR(centre.direction, Vec3(R.col(2)), kTol);
  // One focal length right and down: 45° between +x and +z, and +y and +z, in the camera.
  const Ray corner = seampath::cad::unproject(cam, cam.cx + cam.fx, cam.cy + cam.fy);
  EXPECT_VEC_NEAR(corner.direction, Vec3(R * Vec3(1, 1, 1).normalized()), kTol);
  EXPECT_NEAR(corner.direction.norm(), 1.0, kTol);
}

TEST(Picking, BatchWithThreadsEqualsOneByOne) {
  const TriangleMesh cube = unit_cube();
  const RayScene scene(cube);
  std::vector<Ray> rays;
  for (int i = 0; i < 2000; ++i)  // a fan of rays through the cube, some missing it
    rays.push_back({{-2, 0.5, 0.5}, {1, std::sin(i * 0.01) * 0.6, std::cos(i * 0.013) * 0.6}});
  const std::vector<Pick> batch = seampath::cad::pick(scene, cube, rays, 2);
  int hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Pick one = pick_one(scene, cube, rays[i]);
    ASSERT_EQ(batch[i].hit, one.hit);
    hits += one.hit;
    EXPECT_EQ(batch[i].p2, one.p2);
    EXPECT_EQ(batch[i].triangle, one.triangle);
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 2000);
}

}  // namespace
