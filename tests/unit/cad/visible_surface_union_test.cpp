// The visible surface of several views (issue 15): the union of what each view sees, each point
// once. Expectations are exact areas of faces and regions, and binomial tolerances for counts.
#include "seampath/cad/visible_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace seampath::cad {
namespace {

using geom::Vec3;

// [0,10]×[0,20]×[0,30], two triangles per face, wound outwards.
geom::TriangleMesh box() {
  geom::TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? 10 : 0, k & 2 ? 20 : 0, k & 4 ? 30 : 0);
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  return m;
}

// Floor z = 0 over [−100, 100]² (normal +z) and a wall x = 50, y ∈ [−20, 20], z ∈ [0, h] (normal −x).
geom::TriangleMesh floor_and_wall(double h) {
  geom::TriangleMesh m;
  m.vertices = {{-100, -100, 0}, {100, -100, 0}, {100, 100, 0}, {-100, 100, 0},
                {50, -20, 0},    {50, 20, 0},    {50, 20, h},   {50, -20, h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 7, 6}, {4, 6, 5}};
  return m;
}

// A camera at `eye` looking straight down (camera x → +x, y → −y, z → −z), f = 500 px.
PerspectiveView down_camera(const Vec3& eye, int size = 1001) {
  PerspectiveView v;
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  v.pose = {eye, Eigen::Quaterniond(R)};
  v.fx = v.fy = 500;
  v.cx = v.cy = (size - 1) / 2.0;
  v.width = v.height = size;
  return v;
}

// A camera on the −x side of the box at (−100, y, 15) looking along +x, f = 100 px, 11×11 pixels:
// it sees y ± 5.5, z ∈ 15 ± 5.5 of the face x = 0 (100 mm away).
PerspectiveView side_camera(double y) {
  PerspectiveView v;
  Eigen::Matrix3d R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // columns (0,1,0), (0,0,1), (1,0,0)
  v.pose = {Vec3(-100, y, 15), Eigen::Quaterniond(R)};
  v.fx = v.fy = 100;
  v.cx = v.cy = 5;
  v.width = v.height = 11;
  return v;
}

VisibilityOptions options(View first, std::vector<ViewPair> more, std::size_t n) {
  VisibilityOptions o;
  o.view = std::move(first);
  o.more_views = std::move(more);
  o.max_points = n;
  return o;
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

// 5σ of a binomial count with n trials and probability p.
double five_sigma(double n, double p) { return 5 * std::sqrt(n * p * (1 - p)); }

TEST(VisibleUnion, OppositeViewsSeeTheSumOfTheirFaces) {
  // Along +x only x = 0 (600 mm²) faces the view, along −x only x = 10: every candidate is
  // visible, so the union's area is exact and the samples split 1:1.
  const auto mesh = box();
  const raycast::RayScene scene(mesh);
  const std::size_t n = 4000;
  const auto s = sample_visible_surface(scene, mesh, options(OrthographicView{Vec3(1, 0, 0)}, {{OrthographicView{Vec3(-1, 0, 0)}, {}}}, n));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_NEAR(s->visible_area_mm2, 1200, 1e-9);
  ASSERT_EQ(s->samples.points.size(), n);
  int on_x0 = 0, on_x10 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = s->samples.points[i];
    const Vec3& nrm = s->samples.normals[i];
    if (std::abs(p.x()) < 1e-9) {
      ++on_x0;
      EXPECT_TRUE(nrm.isApprox(Vec3(-1, 0, 0)));
    } else {
      ASSERT_NEAR(p.x(), 10, 1e-9) << p.transpose();  // seen only by the second view
      ++on_x10;
      EXPECT_TRUE(nrm.isApprox(Vec3(1, 0, 0)));
    }
  }
  EXPECT_EQ(on_x0 + on_x10, static_cast<int>(n));
  EXPECT_NEAR(on_x10, n / 2.0, five_sigma(n, 0.5));
}

TEST(VisibleUnion, OverlapIsCountedOnce) {
  // Two 11×11 px cameras on face x = 0: y ∈ [4.5, 15.5] and y ∈ [9.5, 20.5] ∩ [0, 20], both
  // z ∈ [9.5, 20.5]. Union y ∈ [4.5, 20]: 15.5 × 11 = 170.5 mm² (not 121 + 115.5 = 236.5);
  // overlap y ∈ [9.5, 15.5]: 66 mm². Candidates: the face, 600 mm².
  const auto mesh = box();
  const raycast::RayScene scene(mesh);
  const std::size_t n = 5000;
  const auto s = sample_visible_surface(scene, mesh, options(side_camera(10), {{side_camera(15), {}}}, n));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->samples.points.size(), n);
  const double union_area = 170.5, p = union_area / 600, drawn = n / p;
  // The estimate is 600 × accepted / drawn: σ = 600·sqrt(p(1 − p)/drawn).
  EXPECT_NEAR(s->visible_area_mm2, union_area, 5 * 600 * std::sqrt(p * (1 - p) / drawn));
  int overlap = 0, first_only = 0, second_only = 0;
  for (const Vec3& q : s->samples.points) {
    ASSERT_LT(std::abs(q.x()), 1e-9);
    ASSERT_TRUE(q.y() >= 4.5 - 1e-9 && q.y() <= 20 + 1e-9 && q.z() >= 9.5 - 1e-9 && q.z() <= 20.5 + 1e-9) << q.transpose();
    (q.y() < 9.5 ? first_only : q.y() > 15.5 ? second_only : overlap)++;
  }
  // Uniform over the union: shares 66, 55 and 49.5 of 170.5 (doubled density in the overlap
  // would give it 132 / 236.5 = 56 % instead of 39 %).
  EXPECT_NEAR(overlap, n * 66 / union_area, five_sigma(n, 66 / union_area));
  EXPECT_NEAR(first_only, n * 55 / union_area, five_sigma(n, 55 / union_area));
  EXPECT_NEAR(second_only, n * 49.5 / union_area, five_sigma(n, 49.5 / union_area));

  // density × union area points: 4 × 600 candidates drawn, each kept with probability p.
  auto o = options(side_camera(10), {{side_camera(15), {}}}, 1'000'000);
  o.density_per_mm2 = 4;
  const auto dense = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(dense.has_value());
  EXPECT_NEAR(static_cast<double>(dense->samples.points.size()), 4 * union_area, five_sigma(4 * 600, p));
}

TEST(VisibleUnion, PointHiddenFromTheFirstViewIsKeptWhenTheSecondSeesIt) {
  // A wall 40 mm high at x = 50. From (0, 0, 100) the floor behind it, x ∈ (50, 250/3), |y| < 0.4x,
  // is hidden: 0.4·((250/3)² − 50²) = 1777.8 mm². From (100, 0, 100) the wall is a back face and
  // all the floor x ∈ (50, 100] is in view. Together they see the whole floor and the wall face:
  // 40,000 + 1,600 mm², every candidate, so the union's area is exact.
  const auto mesh = floor_and_wall(40);
  const raycast::RayScene scene(mesh);
  const Vec3 eye1(0, 0, 100), eye2(100, 0, 100);
  const std::size_t n = 20000;
  const auto one = sample_visible_surface(scene, mesh, options(down_camera(eye1), {}, n));
  const auto both = sample_visible_surface(scene, mesh, options(down_camera(eye1), {{down_camera(eye2), {}}}, n));
  ASSERT_TRUE(one.has_value() && both.has_value());
  const double shadow = 0.4 * (250.0 / 3 * 250.0 / 3 - 2500);
  EXPECT_NEAR(both->visible_area_mm2, 41600, 1e-6);
  const double p1 = (41600 - shadow) / 41600;
  EXPECT_NEAR(one->visible_area_mm2, 41600 - shadow, 5 * 41600 * std::sqrt(p1 * (1 - p1) / (n / p1)));

  auto in_shadow = [](const Vec3& q) { return q.z() == 0 && q.x() > 50 && q.x() < 250.0 / 3 && std::abs(q.y()) < 0.4 * q.x(); };
  int hidden_from_first = 0;
  for (const Vec3& q : both->samples.points) {
    hidden_from_first += in_shadow(q);
    EXPECT_TRUE(!clearly_hidden(mesh, eye1, q) || !clearly_hidden(mesh, eye2, q)) << q.transpose();
  }
  EXPECT_NEAR(hidden_from_first, n * shadow / 41600, five_sigma(n, shadow / 41600));
  for (const Vec3& q : one->samples.points) EXPECT_FALSE(clearly_hidden(mesh, eye1, q)) << q.transpose();
}

TEST(VisibleUnion, EachViewHasItsOwnSecondCentre) {
  // A wall 5 mm high. View 1: the camera at (0, 0, 100) with a projector at (−200, 0, 20), which
  // cannot light the floor x ∈ (55, 100), |y| < 15 behind the wall (1,350 mm²). View 2: the same
  // camera with a projector at (300, 0, 20), which can. The union is what the camera alone sees:
  // the floor but its shadow x ∈ (50, 52.63), |y| < 0.4x (0.4·(52.63² − 50²) = 108.0 mm²), plus
  // the wall (200 mm², lit by projector 1).
  const auto mesh = floor_and_wall(5);
  const raycast::RayScene scene(mesh);
  const std::size_t n = 20000;
  const auto s = sample_visible_surface(
      scene, mesh, [&] {
        auto o = options(down_camera({0, 0, 100}), {{down_camera({0, 0, 100}), Vec3(300, 0, 20)}}, n);
        o.second_centre = Vec3(-200, 0, 20);
        return o;
      }());
  ASSERT_TRUE(s.has_value()) << s.error().message;
  const double x_cam = 50 / (1 - 5.0 / 100), camera_shadow = 0.4 * (x_cam * x_cam - 2500);
  const double union_area = 40000 - camera_shadow + 200, p = union_area / 40200;
  EXPECT_NEAR(s->visible_area_mm2, union_area, 5 * 40200 * std::sqrt(p * (1 - p) / (n / p)));
  int lit_by_second_only = 0;
  for (const Vec3& q : s->samples.points) {
    lit_by_second_only += q.z() == 0 && q.x() > 55 && q.x() < 100 && std::abs(q.y()) < 15;
    const bool first = !clearly_hidden(mesh, Vec3(-200, 0, 20), q), second = !clearly_hidden(mesh, Vec3(300, 0, 20), q);
    EXPECT_FALSE(clearly_hidden(mesh, Vec3(0, 0, 100), q)) << q.transpose();
    EXPECT_TRUE(first || second) << q.transpose();
  }
  EXPECT_NEAR(lit_by_second_only, n * 1350 / union_area, five_sigma(n, 1350 / union_area));
}

TEST(VisibleUnion, SameSeedSamePointsWhateverTheThreadsAndTheDepthImageIsTheFirstViews) {
  const auto mesh = box();
  const raycast::RayScene scene(mesh);
  auto o = options(side_camera(10), {{OrthographicView{Vec3(-1, 0, 0)}, {}}}, 800);
  o.seed = 9, o.threads = 1, o.want_depth_image = true;
  const auto a = sample_visible_surface(scene, mesh, o);
  o.threads = 2;
  const auto b = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->samples.points, b->samples.points);
  EXPECT_EQ(a->triangles, b->triangles);
  ASSERT_TRUE(a->depth.has_value());
  EXPECT_EQ(a->depth->width, 11);  // side_camera's image, not the orthographic 1024²
  EXPECT_NEAR(a->depth->depth_mm[5 * 11 + 5], 100, 1e-4);
}

TEST(VisibleUnion, AnInvalidFurtherViewNamesItsIndex) {
  const auto mesh = box();
  const raycast::RayScene scene(mesh);
  auto bad = side_camera(10);
  bad.fx = 0;
  auto r = sample_visible_surface(scene, mesh, options(side_camera(10), {{side_camera(15), {}}, {bad, {}}}, 100));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::invalid_view);
  EXPECT_EQ(r.error().view, 2u);  // more_views[1]
  r = sample_visible_surface(scene, mesh,
                             options(side_camera(10), {{side_camera(15), Vec3(0, std::nan(""), 0)}}, 100));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::invalid_options);
  EXPECT_EQ(r.error().view, 1u);
}

}  // namespace
}  // namespace seampath::cad
