// Queries on surfels and on points with normals, on the dense scene of surfel_scene.hpp: hinted
// against unhinted closest(), closest() and closest_tangent() against a brute-force evaluation of
// the query rule, and local planes at the part's edges.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/registration/scan_surface.hpp"
#include "surfel_scene.hpp"
#include "surfels.hpp"

namespace seampath::registration {
namespace {

using namespace test;  // the dense scene (surfel_scene.hpp) and the parts (synthetic_parts.hpp)

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// 2. A hint is only a shortcut: the hinted match is the unhinted one.

bool same_match(const SurfaceMatch& a, const SurfaceMatch& b, double tol = 1e-12) {
  if (a.found != b.found) return false;
  if (!a.found) return true;
  return (a.point - b.point).cwiseAbs().maxCoeff() <= tol && (a.normal - b.normal).cwiseAbs().maxCoeff() <= tol &&
         std::abs(a.distance_mm - b.distance_mm) <= tol;
}

void print_match(const char* what, const SurfaceMatch& m) {
  std::printf("    %s: found %d point (%.6f %.6f %.6f) normal (%.6f %.6f %.6f) distance %.9f nearest %zu\n", what,
              m.found ? 1 : 0, m.point.x(), m.point.y(), m.point.z(), m.normal.x(), m.normal.y(), m.normal.z(),
              m.distance_mm, m.nearest);
}

// Query points near the surface: CAD sample points moved along their normal by up to ±1.5 mm and
// sideways by up to 1.5 mm (every other one ten times less: where ICP ends), then by T.
std::vector<Vec3> queries_near_surface(const DenseScene& s, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Vec3> out;
  for (std::size_t q = 0; q < n; ++q) {
    const auto i = static_cast<std::size_t>(U(rng) * static_cast<double>(s.cad.points.size()));
    const Vec3& c = s.cad.points[i];
    const Vec3& nrm = s.cad.normals[i];
    const Vec3 t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
    const double scale = q % 2 ? 1.0 : 0.1, a = 2 * std::numbers::pi * U(rng);
    const Vec3 offset = scale * ((3 * U(rng) - 1.5) * nrm + 1.5 * U(rng) * (std::cos(a) * t1 + std::sin(a) * t2));
    out.push_back(s.T_true * (c + offset));
  }
  return out;
}

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  Vec3 v(N(rng), N(rng), N(rng));
  return v.normalized();
}

void check_hints(const ScanSurface& surface, const DenseScene& s, const char* label, std::uint64_t seed) {
  const std::vector<Vec3> queries = queries_near_surface(s, 3000, seed);
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<double> U(0, 1);
  const double gates[3] = {30, 3, 0.5};
  const char* kinds[5] = {"previous (<= 0.05 mm)", "nearby (0.2-1 mm)", "far point", "arbitrary index", "kNoHint"};
  std::size_t mismatch[5] = {}, nearest_differs[5] = {}, hinted[5] = {}, found = 0, printed = 0;
  const std::size_t n_index = 2 * surface.cloud().points.size();  // also past the surfels' range
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Vec3& p = queries[q];
    const double gate = gates[q % 3];
    for (int kind = 0; kind < 5; ++kind) {
      std::size_t hint = ScanSurface::kNoHint;
      if (kind == 0 || kind == 1) {
        const double r = kind == 0 ? 0.05 * U(rng) : 0.2 + 0.8 * U(rng);
        const SurfaceMatch h = surface.closest(p + r * random_direction(rng), 30);
        if (h.found) hint = h.nearest;
      } else if (kind == 2) {
        const auto j = static_cast<std::size_t>(U(rng) * static_cast<double>(s.cad.points.size()));
        const SurfaceMatch h = surface.closest(s.T_true * s.cad.points[j], 30);
        if (h.found) hint = h.nearest;
      } else if (kind == 3) {
        hint = static_cast<std::size_t>(U(rng) * static_cast<double>(n_index));
      }
      if (hint != ScanSurface::kNoHint) ++hinted[kind];
      // Either order: the planes cached by the first query must not change the second's answer.
      SurfaceMatch with, without;
      if ((q + static_cast<std::size_t>(kind)) % 2) {
        with = surface.closest(p, gate, hint);
        without = surface.closest(p, gate);
      } else {
        without = surface.closest(p, gate);
        with = surface.closest(p, gate, hint);
      }
      if (kind == 4) found += without.found ? 1 : 0;
      if (with.found && without.found && with.nearest != without.nearest) ++nearest_differs[kind];
      if (!same_match(with, without)) {
        ++mismatch[kind];
        if (printed++ < 8) {
          std::printf("  [%s] hinted != unhinted: query %zu (%.6f %.6f %.6f), gate %.1f, hint %zu (%s)\n", label, q,
                      p.x(), p.y(), p.z(), gate, hint, kinds[kind]);
          print_match("hinted  ", with);
          print_match("unhinted", without);
        }
      }
    }
  }
  std::printf("[%s] %zu queries (%zu found unhinted), %zu surface points in use:\n", label, queries.size(), found,
              surface.surfel_count() > 0 ? surface.surfel_count() : surface.cloud().points.size());
  for (int kind = 0; kind < 5; ++kind) {
    std::printf("  hint %-22s: %4zu hinted, %zu mismatches, %zu with another nearest\n", kinds[kind], hinted[kind],
                mismatch[kind], nearest_differs[kind]);
    EXPECT_EQ(mismatch[kind], 0u) << label << ", hint " << kinds[kind];
    EXPECT_EQ(nearest_differs[kind], 0u) << label << ", hint " << kinds[kind];
  }
  EXPECT_GT(found, queries.size() / 2);
  EXPECT_GT(hinted[0], queries.size() * 9 / 10);

  // Timing only (no expectation): the ICP case, each query hinted with its own last match.
  std::vector<std::size_t> last(queries.size(), ScanSurface::kNoHint);
  for (std::size_t q = 0; q < queries.size(); ++q)
    if (const SurfaceMatch m = surface.closest(queries[q], 30); m.found) last[q] = m.nearest;
  double sink = 0;
  auto t0 = Clock::now();
  for (int rep = 0; rep < 10; ++rep)
    for (const Vec3& p : queries) sink += surface.closest(p, 30).distance_mm;
  const double plain_ms = ms_since(t0);
  t0 = Clock::now();
  for (int rep = 0; rep < 10; ++rep)
    for (std::size_t q = 0; q < queries.size(); ++q) sink -= surface.closest(queries[q], 30, last[q]).distance_mm;
  const double hinted_ms = ms_since(t0);
  std::printf("  %zu queries x 10: unhinted %.1f ms, hinted with their own last match %.1f ms (sum diff %.3g)\n",
              queries.size(), plain_ms, hinted_ms, sink);
}

TEST(SurfelHintedQuery, SameMatchAsUnhintedOnSurfels) {
  const DenseScene& s = scene();
  ASSERT_GT(s.surfels.surfel_count(), 0u);
  check_hints(s.surfels, s, "surfels", 21);
}

TEST(SurfelHintedQuery, SameMatchAsUnhintedOnPointsWithNormals) {
  const DenseScene& s = scene();
  ASSERT_EQ(s.sparse.surfel_count(), 0u);
  ASSERT_TRUE(s.sparse.cloud().has_normals());
  check_hints(s.sparse, s, "points", 22);
}

// ---------------------------------------------------------------------------------------------
// 2b. The nearest-point-only fast path: the match is the query rule's, recomputed here by brute
// force (ScanSurface::closest's comment): of the `candidates` nearest points within
// gate + max_lateral + spacing (none, or the nearest beyond gate + max_lateral: no match), the
// nearest point's plane and those of the others on another surface (normals > ~10° apart); a plane
// is the point's normal through the centroid of its k nearest on its surface (normals < ~10°);
// the least |h| with |h| ≤ gate and the lateral offset from the point ≤ max_lateral wins.

class BruteForceRule {
 public:
  BruteForceRule(const std::vector<Vec3>& pts, const std::vector<Vec3>& nrm, const ScanSurface& surface,
                 const ScanSurfaceOptions& o)
      : pts_(pts), nrm_(nrm), k_(static_cast<std::size_t>(o.plane_neighbours)),
        candidates_(std::clamp<std::size_t>(o.plane_candidates, 1, 16)), max_lateral_(surface.max_lateral_mm()),
        spacing_(surface.spacing_mm()) {}

  // ambiguous: the float k-d tree may order near-equal distances otherwise (1e-4 mm).
  SurfaceMatch closest(const Vec3& p, double gate, bool& ambiguous) {
    SurfaceMatch m;
    const double reach = gate + max_lateral_ + spacing_;
    const auto near = knn(p, candidates_, reach, ambiguous);
    if (near.empty() || std::sqrt(near[0].first) > gate + max_lateral_) return m;
    const Vec3& first_normal = nrm_[near[0].second];
    double best = kInf;
    for (std::size_t j = 0; j < near.size(); ++j) {
      const std::size_t i = near[j].second;
      if (j > 0 && std::abs(nrm_[i].dot(first_normal)) > kSameSurfaceCos) continue;
      const Vec3 centre = plane_centre(i, ambiguous);
      const Vec3& n = nrm_[i];
      const double h = (p - centre).dot(n);
      const Vec3 to_point = p - pts_[i];
      const double lateral = (to_point - to_point.dot(n) * n).norm();
      if (std::abs(h) > gate || lateral > max_lateral_ || std::abs(h) >= best) continue;
      best = std::abs(h);
      m = SurfaceMatch{true, p - h * n, n, std::abs(h), i};
    }
    return m;
  }

  // ICP's pair (ScanSurface::closest_tangent): the nearest point within gate + max_lateral, its
  // own position and normal as the plane; |h| ≤ gate and the lateral offset ≤ max_lateral.
  SurfaceMatch tangent(const Vec3& p, double gate, bool& ambiguous) const {
    const auto near = knn(p, 1, gate + max_lateral_, ambiguous);
    if (near.empty()) return {};
    const std::size_t i = near[0].second;
    const Vec3& n = nrm_[i];
    const Vec3 to_point = p - pts_[i];
    const double h = to_point.dot(n);
    if (std::abs(h) > gate || (to_point - h * n).norm() > max_lateral_) return {};
    return SurfaceMatch{true, p - h * n, n, std::abs(h), i};
  }

 private:
  static constexpr double kSameSurfaceCos = 0.985;
  static constexpr double kTie = 1e-4;

  // The k nearest within radius, nearest first (squared distance, index).
  std::vector<std::pair<double, std::size_t>> knn(const Vec3& p, std::size_t k, double radius, bool& ambiguous) const {
    std::vector<std::pair<double, std::size_t>> best;  // k + 1 kept, to see a tie at the k-th
    const double r2 = radius * radius;
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const double d2 = (pts_[i] - p).squaredNorm();
      if (d2 > r2 || (best.size() == k + 1 && d2 >= best.back().first)) continue;
      if (best.size() == k + 1) best.pop_back();
      best.insert(std::upper_bound(best.begin(), best.end(), std::make_pair(d2, i)), std::make_pair(d2, i));
    }
    auto d = [&](std::size_t j) { return std::sqrt(best[j].first); };
    if (best.size() > 1 && d(1) - d(0) < kTie) ambiguous = true;  // which one is the nearest
    if (best.size() == k + 1) {
      if (d(k) - d(k - 1) < kTie) ambiguous = true;  // which k
      best.pop_back();
    }
    if (!best.empty() && std::isfinite(radius) && radius - d(best.size() - 1) < 2e-3) ambiguous = true;  // padded radius
    return best;
  }

  Vec3 plane_centre(std::size_t i, bool& ambiguous) {
    if (const auto it = centres_.find(i); it != centres_.end()) {
      ambiguous = ambiguous || it->second.second;
      return it->second.first;
    }
    bool tie = false;
    const auto near = knn(pts_[i], k_, kInf, tie);
    Vec3 c = Vec3::Zero();
    std::size_t same = 0;
    for (const auto& [d2, j] : near)
      if (std::abs(nrm_[j].dot(nrm_[i])) > kSameSurfaceCos) c += pts_[j], ++same;
    c /= static_cast<double>(same);
    centres_[i] = {c, tie};
    ambiguous = ambiguous || tie;
    return c;
  }

  const std::vector<Vec3>& pts_;
  const std::vector<Vec3>& nrm_;
  std::size_t k_, candidates_;
  double max_lateral_, spacing_;
  std::unordered_map<std::size_t, std::pair<Vec3, bool>> centres_;
};

// Queries near the surface at three gates, each answered by `got` and by the brute-force `ref`
// (which flags near-ties of the float tree as ambiguous): no mismatch allowed.
template <class Ref, class Got>
void check_against_rule(const DenseScene& s, const char* label, const char* what, std::size_t count, std::uint64_t seed,
                        Ref&& ref_of, Got&& got_of) {
  const std::vector<Vec3> queries = queries_near_surface(s, count, seed);
  const double gates[3] = {30, 3, 0.5};
  std::size_t mismatch = 0, ambiguous_count = 0, found = 0, printed = 0;
  const auto t0 = Clock::now();
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const double gate = gates[q % 3];
    bool ambiguous = false;
    const SurfaceMatch ref = ref_of(queries[q], gate, ambiguous);
    const SurfaceMatch got = got_of(queries[q], gate);
    found += got.found ? 1 : 0;
    if (ambiguous) {
      ++ambiguous_count;
      continue;
    }
    if (!same_match(ref, got, 1e-9) || (ref.found && ref.nearest != got.nearest)) {
      ++mismatch;
      if (printed++ < 8) {
        std::printf("  [%s] rule != %s: query %zu (%.6f %.6f %.6f), gate %.1f\n", label, what, q, queries[q].x(),
                    queries[q].y(), queries[q].z(), gate);
        print_match("rule ", ref);
        print_match("query", got);
      }
    }
  }
  std::printf("[%s] %zu %s queries against the brute-force rule (%zu found, %zu near-ties skipped): %zu mismatches, %.0f ms\n",
              label, queries.size(), what, found, ambiguous_count, mismatch, ms_since(t0));
  EXPECT_EQ(mismatch, 0u) << label;
  EXPECT_LT(ambiguous_count, queries.size() / 20) << label;
  EXPECT_GT(found, queries.size() / 2) << label;
}

void check_rule(const ScanSurface& surface, const geom::PointCloud& in_use, const DenseScene& s, const char* label,
                std::uint64_t seed) {
  BruteForceRule rule(in_use.points, in_use.normals, surface, ScanSurfaceOptions{});
  check_against_rule(
      s, label, "closest", 1500, seed, [&](const Vec3& p, double gate, bool& amb) { return rule.closest(p, gate, amb); },
      [&](const Vec3& p, double gate) { return surface.closest(p, gate); });
}

void check_tangent_rule(const ScanSurface& surface, const geom::PointCloud& in_use, const DenseScene& s,
                        const char* label, std::uint64_t seed) {
  const BruteForceRule rule(in_use.points, in_use.normals, surface, ScanSurfaceOptions{});
  check_against_rule(
      s, label, "tangent", 3000, seed, [&](const Vec3& p, double gate, bool& amb) { return rule.tangent(p, gate, amb); },
      [&](const Vec3& p, double gate) { return surface.closest_tangent(p, gate); });
  // Beyond the gate plus the border allowance from every scan point: no pair.
  const Vec3 far = surface.bounds().max + Vec3::Constant(50);
  EXPECT_FALSE(surface.closest_tangent(far, 30).found) << label;
}

// The surfels in use: the same reduction (box, voxel, thread count) gives them in the same order.
geom::PointCloud surfels_in_use(const DenseScene& s) {
  geom::PointCloud surf = detail::reduce_to_surfels(s.scan, box_of(s.scan.points), s.surfels.surfel_mm(), 0);
  if (surf.points.size() != s.surfels.surfel_count()) throw std::runtime_error("the reduction differs from the surface's");
  return surf;
}

TEST(SurfelQueryRule, PointsMatchTheBruteForceRule) { check_rule(scene().sparse, scene().sparse_scan, scene(), "points", 31); }

TEST(SurfelQueryRule, SurfelsMatchTheBruteForceRule) {
  check_rule(scene().surfels, surfels_in_use(scene()), scene(), "surfels", 32);
}

TEST(SurfelTangentQuery, PointsMatchTheBruteForceRule) {
  check_tangent_rule(scene().sparse, scene().sparse_scan, scene(), "points", 41);
}

TEST(SurfelTangentQuery, SurfelsMatchTheBruteForceRule) {
  check_tangent_rule(scene().surfels, surfels_in_use(scene()), scene(), "surfels", 42);
}

// ---------------------------------------------------------------------------------------------
// 2c. A local plane's centroid uses its own surface's neighbours only: on an exact (noise-free)
// scan, a query lying on a face near an edge is on its plane, and so is the foot of a match on the
// other face (before, the other face's points pulled a plane's centroid off it by a fraction of the
// spacing). Which face matches is the query rule's: on a sparse scan the `candidates` nearest
// points of a query a fraction of the spacing from the edge may all lie on the other face.

void check_planes_at_edges(const ScanSurface& surface, const DenseScene& s, const char* label) {
  // The planes of the part's faces (CAD frame); a sample point within 1 mm of another face's plane
  // (any of them) is near an edge or a corner.
  const double xs[4] = {-100, 55, 65, 100}, ys[4] = {-75, -5, 5, 75}, zs[4] = {-10, 0, 60, 80};
  const Eigen::Isometry3d& T = s.T_true;
  const Eigen::Isometry3d T_inv = T.inverse();
  std::size_t queries = 0, own_face = 0, off_plane = 0, foot_off_mesh = 0, not_found = 0, printed = 0;
  double worst_own = 0, worst_foot = 0;
  for (std::size_t i = 0; i < s.cad.points.size(); ++i) {
    const Vec3& c = s.cad.points[i];
    const Vec3& n = s.cad.normals[i];
    const int own = nearest_axis(n).first / 2;
    bool near_edge = false;
    for (int a = 0; a < 3 && !near_edge; ++a) {
      if (a == own) continue;
      const double* planes = a == 0 ? xs : a == 1 ? ys : zs;
      for (int k = 0; k < 4; ++k) near_edge = near_edge || std::abs(c[a] - planes[k]) < 1.0;
    }
    if (!near_edge) continue;
    ++queries;
    const SurfaceMatch m = surface.closest(T * c, 1.0);
    if (!m.found) {
      ++not_found;
      continue;
    }
    // The foot, mapped back, lies on the CAD surface (whichever face's plane it is on).
    const SurfaceMatch foot = s.truth.closest(T_inv * m.point, 1.0);
    const double foot_d = foot.found ? foot.distance_mm : kInf;
    worst_foot = std::max(worst_foot, foot_d);
    if (foot_d > 1e-9) ++foot_off_mesh;
    const bool mine = (m.normal - T.linear() * n).norm() < 1e-9;
    if (mine) {
      ++own_face;
      worst_own = std::max(worst_own, m.distance_mm);
      if (m.distance_mm > 1e-9) ++off_plane;
    }
    if ((foot_d > 1e-9 || (mine && m.distance_mm > 1e-9)) && printed++ < 5)
      std::printf("  [%s] CAD point (%.4f %.4f %.4f) normal (%g %g %g): distance %.6f mm, normal (%.4f %.4f %.4f), "
                  "foot %.6f mm off the CAD surface\n",
                  label, c.x(), c.y(), c.z(), n.x(), n.y(), n.z(), m.distance_mm, m.normal.x(), m.normal.y(),
                  m.normal.z(), foot_d);
  }
  std::printf("[%s] %zu on-surface queries within 1 mm of an edge: %zu matched on their own face (worst distance "
              "%.3g mm, %zu off it), feet worst %.3g mm off the CAD surface (%zu beyond 1e-9), %zu not found\n",
              label, queries, own_face, worst_own, off_plane, worst_foot, foot_off_mesh, not_found);
  EXPECT_GT(queries, 1000u);
  EXPECT_GT(own_face, queries * 95 / 100) << label;
  EXPECT_EQ(off_plane, 0u) << label;
  EXPECT_EQ(foot_off_mesh, 0u) << label;
  EXPECT_LT(not_found, queries / 100 + 1) << label;
}

TEST(SurfelPlanes, CentroidUsesOnlyItsOwnSurfaceAtEdges) {
  const DenseScene& s = scene();
  // Exact scans: the dense one reduced to surfels, and a 60k-point one used as points.
  const ScanSurface dense = must(ScanSurface::from_cloud(scan_with_normals(s.cad_dense, s.T_true, 0, 0)));
  ASSERT_GT(dense.surfel_count(), 0u);
  const ScanSurface sparse =
      must(ScanSurface::from_cloud(scan_with_normals(test::visible_sample(s.mesh, kView, 60000, 14), s.T_true, 0, 0)));
  ASSERT_EQ(sparse.surfel_count(), 0u);
  check_planes_at_edges(dense, s, "surfels, exact");
  check_planes_at_edges(sparse, s, "points, exact");
}

}  // namespace
}  // namespace seampath::registration
