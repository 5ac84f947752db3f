// RayScene against hand-computed hits and against a brute-force double-precision reference.
#include "seampath/raycast/ray_scene.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <thread>

namespace {

using seampath::raycast::Ray;
using seampath::raycast::RayHit;
using seampath::raycast::RayScene;
using seampath::geom::TriangleMesh;
using seampath::geom::Vec3;

// One triangle in the plane z = 0 with corners chosen so that u, v are easy to check by hand.
TriangleMesh single_triangle() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {4, 0, 0}, {0, 2, 0}};
  m.triangles = {{0, 1, 2}};
  return m;
}

TEST(RayScene, HitIsRefinedInDoublePrecision) {
  const RayScene scene(single_triangle());
  // 0.1 and 0.3 are not floats: a float-only answer would be off by ~1e-8.
  const RayHit hit = scene.intersect(Ray{{0.1, 0.3, 7.0}, {0, 0, -1}});
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.triangle, 0u);
  EXPECT_NEAR(hit.t, 7.0, 1e-12);
  EXPECT_NEAR(hit.u, 0.1 / 4, 1e-12);  // point = (1−u−v)·v0 + u·v1 + v·v2
  EXPECT_NEAR(hit.v, 0.3 / 2, 1e-12);
  EXPECT_EQ(hit.normal, Vec3(0, 0, 1));
}

TEST(RayScene, NonUnitDirectionScalesT) {
  const RayScene scene(single_triangle());
  const RayHit unit = scene.intersect(Ray{{1, 0.5, 4}, {0, 0, -1}});
  const RayHit twice = scene.intersect(Ray{{1, 0.5, 4}, {0, 0, -2}});
  ASSERT_TRUE(unit.hit && twice.hit);
  EXPECT_NEAR(unit.t, 4.0, 1e-12);
  EXPECT_NEAR(twice.t, 2.0, 1e-12);
}

TEST(RayScene, RespectsTheTInterval) {
  const RayScene scene(single_triangle());
  const Ray ray{{1, 0.5, 4}, {0, 0, -1}};
  EXPECT_TRUE(scene.intersect(ray, 0, 5).hit);
  EXPECT_FALSE(scene.intersect(ray, 0, 3).hit);
  EXPECT_FALSE(scene.intersect(ray, 5).hit);
  EXPECT_FALSE(scene.intersect(ray, 3, 1).hit);         // empty interval
  EXPECT_FALSE(scene.intersect(Ray{{1, 0.5, 4}, {0, 0, 1}}).hit);  // triangle behind the origin
}

TEST(RayScene, Occluded) {
  const RayScene scene(single_triangle());
  const Ray ray{{1, 0.5, 4}, {0, 0, -1}};  // the triangle is at t = 4
  EXPECT_TRUE(scene.occluded(ray, 0, 10));
  EXPECT_TRUE(scene.occluded(ray, 3.5, 4.5));
  EXPECT_FALSE(scene.occluded(ray, 0, 3.5));
  EXPECT_FALSE(scene.occluded(ray, 4.5, 10));
  EXPECT_FALSE(scene.occluded(Ray{{5, 5, 4}, {0, 0, -1}}, 0, 10));
}

TEST(RayScene, EmptyMeshMissesAndBadIndicesThrow) {
  const RayScene empty{TriangleMesh{}};
  EXPECT_FALSE(empty.intersect(Ray{{0, 0, 1}, {0, 0, -1}}).hit);
  EXPECT_FALSE(empty.occluded(Ray{{0, 0, 1}, {0, 0, -1}}, 0, 10));
  TriangleMesh bad = single_triangle();
  bad.triangles.push_back({0, 1, 3});
  EXPECT_THROW(RayScene{bad}, std::invalid_argument);
}

// ---- random mesh, brute-force reference ------------------------------------------------------

// Small random triangles in [-1, 1]³ (they interpenetrate, which exercises ties). Unit scale
// keeps float rounding of the vertices (~1e-7) well below the 1e-6 tolerance on p2.
TriangleMesh random_mesh(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> centre(-1, 1), offset(-0.15, 0.15);
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const Vec3 c(centre(rng), centre(rng), centre(rng));
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + Vec3(offset(rng), offset(rng), offset(rng)));
    m.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  return m;
}

std::vector<Ray> random_rays(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> origin(-2, 2), target(-1, 1), any(-1, 1);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const Vec3 o(origin(rng), origin(rng), origin(rng));
    // Mostly aimed into the cloud (hits), some in any direction (misses); never unit length.
    const Vec3 d = i % 5 == 0 ? Vec3(any(rng), any(rng), any(rng)) : Vec3(target(rng), target(rng), target(rng)) - o;
    rays.push_back({o, d});
  }
  return rays;
}

struct Reference {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();
  std::uint32_t triangle = 0;
  double margin = 0;  // min(u, v, 1−u−v): how far inside the triangle the hit is
};

// Möller–Trumbore over every triangle, written independently of the implementation.
Reference brute_force(const TriangleMesh& m, const Ray& ray) {
  Reference best;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Vec3& a = m.vertices[m.triangles[i][0]];
    const Vec3 e1 = m.vertices[m.triangles[i][1]] - a, e2 = m.vertices[m.triangles[i][2]] - a;
    const Vec3 p = ray.direction.cross(e2);
    const double det = e1.dot(p);
    if (det == 0) continue;
    const Vec3 s = ray.origin - a, q = s.cross(e1);
    const double u = s.dot(p) / det, v = ray.direction.dot(q) / det, t = e2.dot(q) / det;
    if (u < 0 || v < 0 || u + v > 1 || t < 0 || t >= best.t) continue;
    best = {true, t, static_cast<std::uint32_t>(i), std::min({u, v, 1 - u - v})};
  }
  return best;
}

TEST(RayScene, AgreesWithBruteForceOnRandomMesh) {
  std::mt19937_64 rng(20240611);
  const TriangleMesh mesh = random_mesh(rng, 2000);
  const std::vector<Ray> rays = random_rays(rng, 10000);
  const RayScene scene(mesh);
  const std::vector<RayHit> hits = scene.intersect(rays);
  const std::vector<Vec3> normals = seampath::geom::compute_face_normals(mesh);
  constexpr double kGrazing = 1e-5;  // float vertices may move an edge by ~1e-7
  int hits_seen = 0, grazing = 0, ties = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Reference ref = brute_force(mesh, rays[i]);
    const RayHit& got = hits[i];
    hits_seen += ref.hit;
    const double scale = rays[i].direction.norm();
    if (ref.hit != got.hit) {
      // Only a hit on an edge may be seen by one side and not the other.
      const double margin = ref.hit ? ref.margin : std::min({got.u, got.v, 1 - got.u - got.v});
      EXPECT_LT(margin, kGrazing) << "ray " << i;
      ++grazing;
      continue;
    }
    if (!ref.hit) continue;
    EXPECT_LT((got.normal - normals[got.triangle]).norm(), 1e-12) << "ray " << i;
    if (ref.triangle == got.triangle) {
      EXPECT_NEAR(got.t * scale, ref.t * scale, 1e-9) << "ray " << i;
      continue;
    }
    // Two triangles at (nearly) the same distance, or Embree passing through an edge of the
    // first triangle: then the distances must agree, or the reference hit must be grazing.
    ++ties;
    if (std::abs(got.t - ref.t) * scale > 1e-6) {
      EXPECT_LT(ref.margin, kGrazing) << "ray " << i;
      ++grazing;
    }
  }
  EXPECT_GT(hits_seen, 5000);  // the test really exercises hits
  EXPECT_LE(grazing + ties, 10);
  RecordProperty("grazing", grazing);
  RecordProperty("ties", ties);
}

TEST(RayScene, BatchEqualsSingleRayForAnyThreadCount) {
  std::mt19937_64 rng(7);
  const TriangleMesh mesh = random_mesh(rng, 500);
  const std::vector<Ray> rays = random_rays(rng, 3000);
  const RayScene scene(mesh);
  for (unsigned threads : {1u, 2u, 0u, 7u}) {
    const std::vector<RayHit> batch = scene.intersect(rays, threads);
    ASSERT_EQ(batch.size(), rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const RayHit single = scene.intersect(rays[i]);
      ASSERT_EQ(batch[i].hit, single.hit) << "ray " << i << " threads " << threads;
      if (!single.hit) continue;
      EXPECT_EQ(batch[i].triangle, single.triangle);
      EXPECT_EQ(batch[i].t, single.t);  // packet vs rtcIntersect1, then the same double refinement
      EXPECT_EQ(batch[i].u, single.u);
      EXPECT_EQ(batch[i].v, single.v);
    }
  }
  EXPECT_TRUE(scene.intersect(std::span<const Ray>{}).empty());
  std::vector<RayHit> into(rays.size());
  scene.intersect_into(rays, into);
  for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(into[i].t, scene.intersect(rays[i]).t);
  EXPECT_THROW(scene.intersect_into(rays, std::span(into).first(3)), std::invalid_argument);
}

TEST(RayScene, ScenesCanBeBuiltConcurrently) {  // the shared device is created once, safely
  std::vector<std::thread> builders;
  std::vector<int> ok(4, 0);
  for (int k = 0; k < 4; ++k)
    builders.emplace_back([&ok, k] {
      const RayScene scene(single_triangle());
      ok[k] = scene.intersect(Ray{{1, 0.5, 1}, {0, 0, -1}}).hit;
    });
  for (auto& b : builders) b.join();
  EXPECT_EQ(ok, std::vector<int>(4, 1));
}

}  // namespace
