// RayScene::closest_point against hand-computed closest points and a brute-force reference, and
// RayScene::intersect_coherent against intersect (the same triangles, t to float rounding).
#include "seampath/raycast/ray_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace {

using seampath::geom::TriangleMesh;
using seampath::geom::Vec3;
using seampath::raycast::PacketHit;
using seampath::raycast::Ray;
using seampath::raycast::RayScene;

// The unit square [0,1]² in z = 0 as two triangles (0: lower right, 1: upper left of x = y).
TriangleMesh unit_square() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(ClosestPoint, InsideAFaceIsTheFootOfThePerpendicular) {
  const RayScene scene(unit_square());
  const auto c = scene.closest_point(Vec3(0.7, 0.2, 0.3), 1.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR((c->point - Vec3(0.7, 0.2, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(c->triangle, 0u);
  EXPECT_NEAR(c->distance, 0.3, 1e-15);
  const auto upper = scene.closest_point(Vec3(0.2, 0.7, -0.4), 1.0);
  ASSERT_TRUE(upper);
  EXPECT_EQ(upper->triangle, 1u);
  EXPECT_NEAR(upper->distance, 0.4, 1e-15);
}

TEST(ClosestPoint, BeyondAnEdgeOrACornerIsOnTheBoundary) {
  const RayScene scene(unit_square());
  const auto edge = scene.closest_point(Vec3(1.5, 0.25, 0), 1.0);  // beside the edge x = 1
  ASSERT_TRUE(edge);
  EXPECT_NEAR((edge->point - Vec3(1, 0.25, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(edge->distance, 0.5, 1e-15);
  const auto corner = scene.closest_point(Vec3(-0.3, -0.4, 0), 1.0);  // 0.5 from the corner (0, 0)
  ASSERT_TRUE(corner);
  EXPECT_NEAR(corner->point.norm(), 0, 1e-15);
  EXPECT_NEAR(corner->distance, 0.5, 1e-15);
}

TEST(ClosestPoint, NothingBeyondTheRadiusAndNoneForBadQueries) {
  const RayScene scene(unit_square());
  EXPECT_FALSE(scene.closest_point(Vec3(0.5, 0.5, 2.0), 1.9));
  EXPECT_TRUE(scene.closest_point(Vec3(0.5, 0.5, 2.0), 2.1));
  EXPECT_TRUE(scene.closest_point(Vec3(0.5, 0.5, 1e6), std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(scene.closest_point(Vec3(0.5, 0.5, 0.1), 0.0));
  EXPECT_FALSE(scene.closest_point(Vec3(0.5, 0.5, 0.1), std::nan("")));
  EXPECT_FALSE(scene.closest_point(Vec3(std::nan(""), 0.5, 0.1), 1.0));
  EXPECT_FALSE(RayScene(TriangleMesh{}).closest_point(Vec3::Zero(), 10.0));
}

// Closest point on a triangle by brute force: the interior foot if inside, else the best of the
// three edges (each a clamped projection).
Vec3 brute_closest(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 foot = p - (p - a).dot(n) * n;
  auto inside = [&](const Vec3& x, const Vec3& y) { return (y - x).cross(foot - x).dot(n) >= 0; };
  if (inside(a, b) && inside(b, c) && inside(c, a)) return foot;
  Vec3 best = a;
  for (auto [x, y] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const double s = std::clamp((p - x).dot(y - x) / (y - x).squaredNorm(), 0.0, 1.0);
    const Vec3 q = x + s * (y - x);
    if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
  }
  return best;
}

TEST(ClosestPoint, AgreesWithBruteForceOnRandomTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  TriangleMesh m;
  for (int i = 0; i < 300; ++i) {
    const Vec3 centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) m.vertices.push_back(centre + Vec3(u(rng), u(rng), u(rng)) * 0.2);
    m.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  const RayScene scene(m);
  for (int q = 0; q < 2000; ++q) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : m.triangles)
      best = std::min(best, (brute_closest(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) - p).norm());
    const auto c = scene.closest_point(p, 3.0);
    if (best > 3.0) {
      EXPECT_FALSE(c) << "query " << q;
      continue;
    }
    ASSERT_TRUE(c) << "query " << q;
    EXPECT_NEAR(c->distance, best, 1e-9) << "query " << q;
    EXPECT_NEAR((c->point - p).norm(), c->distance, 1e-12);
  }
}

TEST(CoherentPacket, SameTrianglesAsIntersect) {
  const RayScene scene(unit_square());
  std::vector<Ray> rays;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)  // a 4×4 grid of parallel rays, one off the square
      rays.push_back(Ray{{0.1 + 0.3 * c, 0.05 + 0.3 * r, 2.0}, {0, 0, -1}});
  rays[15].origin.x() = 5;
  std::vector<PacketHit> hits(rays.size());
  scene.intersect_coherent(rays, std::numeric_limits<float>::infinity(), hits);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const auto exact = scene.intersect(rays[k]);
    ASSERT_EQ(hits[k].hit, exact.hit) << k;
    if (!exact.hit) continue;
    EXPECT_EQ(hits[k].triangle, exact.triangle) << k;
    EXPECT_NEAR(hits[k].t, exact.t, 1e-6) << k;
  }
  EXPECT_FALSE(hits[15].hit);
  // t_max cuts the packet short; fewer lanes than 16 are fine; more are refused.
  scene.intersect_coherent(std::span(rays).first(3), 1.5f, std::span(hits).first(3));
  EXPECT_FALSE(hits[0].hit || hits[1].hit || hits[2].hit);
  std::vector<Ray> too_many(17, rays[0]);
  std::vector<PacketHit> out(17);
  EXPECT_THROW(scene.intersect_coherent(too_many, 10.f, out), std::invalid_argument);
}

}  // namespace
