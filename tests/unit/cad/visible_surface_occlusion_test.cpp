// Visible surface with occlusion: a wall on a floor seen from above, optionally with a second
// centre low on one side (a projector); every sample is checked against a brute-force reference.
#include "seampath/cad/visible_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace seampath::cad {
namespace {

using geom::Vec3;

// Floor z = 0 over [−100, 100]² (normal +z) and a wall x = 50, y ∈ [−20, 20], z ∈ [0, h] (normal −x).
geom::TriangleMesh floor_and_wall(double h) {
  geom::TriangleMesh m;
  m.vertices = {{-100, -100, 0}, {100, -100, 0}, {100, 100, 0}, {-100, 100, 0},
                {50, -20, 0},    {50, 20, 0},    {50, 20, h},   {50, -20, h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 7, 6}, {4, 6, 5}};
  return m;
}

// Brute force in double: does a triangle cut the segment from → p clearly inside (margins 1e-6)?
bool clearly_hidden(const geom::TriangleMesh& m, const Vec3& from, const Vec3& p) {
  const Vec3 d = p - from;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
    const Vec3 pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-12) continue;
    const Vec3 s = from - a, qv = s.cross(e1);
    const double u = s.dot(pv) / det, v = d.dot(qv) / det, tt = e2.dot(qv) / det;
    if (u > 1e-6 && v > 1e-6 && u + v < 1 - 1e-6 && tt > 1e-6 && tt < 1 - 1e-6) return true;
  }
  return false;
}

VisibilityOptions top_camera(std::size_t n) {
  PerspectiveView v;  // at (0, 0, 100) looking down: camera x → +x, camera y → −y, z → −z
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  v.pose = {Vec3(0, 0, 100), Eigen::Quaterniond(R)};
  v.fx = v.fy = 500;
  v.cx = v.cy = 500;
  v.width = v.height = 1001;  // ±100.1 mm at the floor
  VisibilityOptions o;
  o.view = v;
  o.max_points = n;
  return o;
}

const Vec3 kCamera(0, 0, 100);
const Vec3 kProjector(-200, 0, 20);

int count_in(const VisibleSurface& s, double x0, double x1, double y_abs_min, double y_abs_max) {
  int n = 0;
  for (const Vec3& p : s.samples.points)
    n += p.z() == 0 && p.x() > x0 && p.x() < x1 && std::abs(p.y()) > y_abs_min && std::abs(p.y()) < y_abs_max;
  return n;
}

TEST(VisibleOcclusion, TallWallHidesTheFloorBehindItFromTheCamera) {
  // From (0,0,100) the segment to (x, y, 0) crosses x = 50 at height 100·(1 − 50/x): below 40 for
  // x < 83.3, so the floor x ∈ (55, 80), |y| < 20 lies in the wall's shadow.
  const auto mesh = floor_and_wall(40);
  const seampath::raycast::RayScene scene(mesh);
  const auto s = sample_visible_surface(scene, mesh, top_camera(20000));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(count_in(*s, 55, 80, 0, 20), 0);
  EXPECT_GT(count_in(*s, 55, 80, 45, 100), 0);
  for (const Vec3& p : s->samples.points) EXPECT_FALSE(clearly_hidden(mesh, kCamera, p)) << p.transpose();
}

TEST(VisibleOcclusion, SecondCentreKeepsOnlyWhatBothSee) {
  // A wall 5 mm high: the camera sees the floor behind it from x > 52.6 on; from the projector
  // at (−200, 0, 20) the segment to (x, y, 0), x ∈ (55, 100], crosses x = 50 below 3.4 mm at
  // |y|·250/(x + 200) < 20, so the floor x ∈ (55, 100), |y| < 15 is seen by the camera only.
  const auto mesh = floor_and_wall(5);
  const seampath::raycast::RayScene scene(mesh);
  auto o = top_camera(20000);
  const auto camera_only = sample_visible_surface(scene, mesh, o);
  o.second_centre = kProjector;
  const auto both = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(camera_only.has_value() && both.has_value());

  const double shadow = 45.0 * 30, lit = 45.0 * 130;  // the two floor regions, mm²
  const int n_shadow = count_in(*camera_only, 55, 100, 0, 15);
  EXPECT_NEAR(n_shadow, 20000 * shadow / camera_only->visible_area_mm2, 5 * std::sqrt(20000 * shadow / 40000));
  EXPECT_EQ(count_in(*both, 55, 100, 0, 15), 0);
  EXPECT_NEAR(count_in(*both, 55, 100, 35, 100), 20000 * lit / both->visible_area_mm2,
              5 * std::sqrt(20000 * lit / both->visible_area_mm2));
  EXPECT_LT(both->visible_area_mm2, camera_only->visible_area_mm2 - 0.8 * shadow);
  for (const Vec3& p : both->samples.points) {
    EXPECT_FALSE(clearly_hidden(mesh, kCamera, p)) << p.transpose();
    EXPECT_FALSE(clearly_hidden(mesh, kProjector, p)) << p.transpose();
  }
}

TEST(VisibleOcclusion, ThreeFacesOfABoxSeenFromACorner) {
  geom::TriangleMesh m;  // [0,10]×[0,20]×[0,30], outward-wound
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? 10 : 0, k & 2 ? 20 : 0, k & 4 ? 30 : 0);
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  const seampath::raycast::RayScene scene(m);
  const Vec3 eye(-50, 45, 60), target(5, 10, 15);
  const Vec3 z = (target - eye).normalized(), x = z.cross(Vec3::UnitZ()).normalized(), y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  auto o = top_camera(6000);
  auto& v = std::get<PerspectiveView>(o.view);
  v.pose = {eye, Eigen::Quaterniond(R)};
  const auto s = sample_visible_surface(scene, m, o);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  // Seen: x = 0 (600 mm²), y = 20 (300 mm²), z = 30 (200 mm²), each whole (the box is convex).
  EXPECT_NEAR(s->visible_area_mm2, 1100, 1e-6);
  int on[3] = {};
  for (std::size_t i = 0; i < s->samples.points.size(); ++i) {
    const Vec3& p = s->samples.points[i];
    const Vec3& n = s->samples.normals[i];
    const bool fx = std::abs(p.x()) < 1e-9, fy = std::abs(p.y() - 20) < 1e-9, fz = std::abs(p.z() - 30) < 1e-9;
    ASSERT_TRUE(fx || fy || fz) << p.transpose();
    EXPECT_GT(n.dot(eye - p), 0);
    on[fx ? 0 : fy ? 1 : 2]++;
    EXPECT_FALSE(clearly_hidden(m, eye, p));
  }
  const double expected[3] = {600, 300, 200};
  for (int f = 0; f < 3; ++f)
    EXPECT_NEAR(on[f], 6000 * expected[f] / 1100, 5 * std::sqrt(6000 * expected[f] / 1100));
}

}  // namespace
}  // namespace seampath::cad
