// Dense scans reduced to surfels, hinted, nearest-point-only and tangent queries, ICP on a subsample and
// same-surface plane centroids, on the plate part of icp_synthetic_test.cpp: a ~400k-point scan
// with normals seen along kView, moved by a known T, Gaussian noise σ = 0.05 mm per coordinate.
// The expectations come from the geometry (the CAD mesh and its axis-aligned faces, the noise
// level, the known pose), from the queries' own contract (a hint never changes a match) and, for
// the query rule, from a brute-force evaluation of it, not from the code under test.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/registration/scan_surface.hpp"
#include "surfels.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;
using Clock = std::chrono::steady_clock;

// As icp_synthetic_test.cpp: the base top, the web's −y side, the gusset's −x side, the plate tops.
const Vec3 kView(0.35, 0.45, -1);
constexpr double kSigma = 0.05;
constexpr double kInf = std::numeric_limits<double>::infinity();

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// CAD-frame samples with normals → scan frame: T·p + N(0, σ²) per coordinate, normals R·n.
geom::PointCloud scan_with_normals(const geom::PointCloud& cad, const Eigen::Isometry3d& T, double sigma,
                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0, sigma);
  geom::PointCloud out;
  out.points.reserve(cad.points.size());
  out.normals.reserve(cad.points.size());
  for (std::size_t i = 0; i < cad.points.size(); ++i) {
    const Vec3 noise = sigma > 0 ? Vec3(N(rng), N(rng), N(rng)) : Vec3::Zero();
    out.points.push_back(T * cad.points[i] + noise);
    out.normals.push_back(T.linear() * cad.normals[i]);
  }
  return out;
}

// Which of +x, −x, +y, −y, +z, −z (0..5) a normal is nearest, and its angle (deg) to that axis.
std::pair<int, double> nearest_axis(const Vec3& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  const double c = std::min(1.0, std::abs(n[axis]) / n.norm());
  return {2 * axis + (n[axis] < 0 ? 1 : 0), std::acos(c) * 180 / std::numbers::pi};
}

geom::Aabb box_of(const std::vector<Vec3>& pts) {
  geom::Aabb b;
  for (const Vec3& p : pts) b.min = b.min.cwiseMin(p), b.max = b.max.cwiseMax(p);
  return b;
}

ScanSurface must(tl::expected<ScanSurface, Error> s) {
  if (!s) throw std::runtime_error("ScanSurface: " + s.error().message);
  return std::move(*s);
}

ScanSurfaceOptions no_surfels() {
  ScanSurfaceOptions o;
  o.surfel_min_points = 0;
  return o;
}

struct DenseScene {
  geom::TriangleMesh mesh = test::plate_part();
  Eigen::Isometry3d T_true = test::make_pose(Vec3(1, 2, 3), 4.0, Vec3(12, -8, 13));
  geom::PointCloud cad_dense = test::visible_sample(mesh, kView, 400000, 11);  // CAD frame, with normals
  geom::PointCloud scan = scan_with_normals(cad_dense, T_true, kSigma, 12);
  geom::PointCloud cad = test::visible_sample(mesh, kView, 40000, 13);  // the ICP sample
  // Below surfel_min_points: used as points (with normals).
  geom::PointCloud sparse_scan = scan_with_normals(test::visible_sample(mesh, kView, 60000, 14), T_true, kSigma, 15);
  ScanSurface truth = must(ScanSurface::from_mesh(mesh));  // exact closest points on the CAD mesh
  ScanSurface surfels = must(ScanSurface::from_cloud(scan));
  ScanSurface points = must(ScanSurface::from_cloud(scan, no_surfels()));
  ScanSurface sparse = must(ScanSurface::from_cloud(sparse_scan));
};

DenseScene make_scene() {
  const auto t0 = Clock::now();
  DenseScene d;
  std::printf("dense scene: %zu scan points, %zu surfels (%.3f mm voxel), %zu CAD sample, %zu sparse scan: %.0f ms\n",
              d.scan.points.size(), d.surfels.surfel_count(), d.surfels.surfel_mm(), d.cad.points.size(),
              d.sparse_scan.points.size(), ms_since(t0));
  return d;
}

// Built once (~1 s): the scan, its surfaces and the CAD sample are shared by every test here.
const DenseScene& scene() {
  static const DenseScene s = make_scene();
  return s;
}

// ---------------------------------------------------------------------------------------------
// 1. Surfels: on the true surface, one face each, one per (voxel, face), the mean of its points.

TEST(SurfelReduction, SurfelsLieOnTheSurfaceAndKeepFacesApart) {
  const DenseScene& s = scene();
  ASSERT_GT(s.scan.points.size(), 350000u);
  ASSERT_TRUE(s.scan.has_normals());
  const geom::Aabb box = box_of(s.scan.points);
  const double voxel = detail::surfel_voxel_mm(box, s.scan.points, 8);  // ~8 points per surfel
  ASSERT_GT(voxel, 0);
  auto t0 = Clock::now();
  const geom::PointCloud surf = detail::reduce_to_surfels(s.scan, box, voxel, 0);
  const double reduce_ms = ms_since(t0);
  ASSERT_TRUE(surf.has_normals());
  ASSERT_GT(surf.points.size(), 0u);

  // The same grouping done here: each scan point's voxel (edge `voxel` from the box's corner) and
  // its CAD face's axis (each face's normals are one vector, one normal bin; faces are 90° apart).
  using Key = std::array<long, 4>;
  auto key_of = [&](const Vec3& p, int face) {
    const Vec3 g = (p - box.min) * (1 / voxel);
    return Key{static_cast<long>(g.x()), static_cast<long>(g.y()), static_cast<long>(g.z()), face};
  };
  struct Group {
    Vec3 sum = Vec3::Zero();
    std::size_t n = 0;
    int matched = 0;
  };
  std::map<Key, Group> groups;
  for (std::size_t i = 0; i < s.scan.points.size(); ++i) {
    Group& g = groups[key_of(s.scan.points[i], nearest_axis(s.cad_dense.normals[i]).first)];
    g.sum += s.scan.points[i];
    ++g.n;
  }

  const Eigen::Isometry3d T_inv = s.T_true.inverse();
  std::size_t off_axis = 0, unmatched = 0, wrong_mean = 0, not_found = 0, beyond_noise = 0, n_small = 0;
  double worst_angle = 0, max_d = 0, max_d_n4 = 0, sum_d = 0, worst_sigmas = 0, sum_expected = 0;
  for (std::size_t k = 0; k < surf.points.size(); ++k) {
    const Vec3 q = T_inv * surf.points[k];
    const Vec3 n = T_inv.linear() * surf.normals[k];
    const auto [face, angle] = nearest_axis(n);
    worst_angle = std::max(worst_angle, angle);
    if (angle > 2.0 && off_axis++ < 5)
      std::printf("  blended surfel %zu: CAD point (%.3f %.3f %.3f), normal (%.4f %.4f %.4f), %.2f deg off axis\n", k,
                  q.x(), q.y(), q.z(), n.x(), n.y(), n.z(), angle);
    const auto it = groups.find(key_of(surf.points[k], face));
    std::size_t count = 0;
    if (it == groups.end()) {
      ++unmatched;
    } else {
      Group& g = it->second;
      count = g.n;
      ++g.matched;
      if ((g.sum / static_cast<double>(g.n) - surf.points[k]).norm() > 1e-9) ++wrong_mean;
    }
    const SurfaceMatch m = s.truth.closest(q, 1.0);
    if (!m.found) {
      ++not_found;
      continue;
    }
    const double d = m.distance_mm;
    max_d = std::max(max_d, d);
    sum_d += d;
    if (count >= 4) max_d_n4 = std::max(max_d_n4, d);
    if (count <= 2) ++n_small;
    // The surfel's offset from its face is the mean of its points' noise along the normal:
    // N(0, σ²/n); 5.5 of those is a ~4e-8 tail per surfel.
    if (count > 0) {
      sum_expected += std::sqrt(2 / std::numbers::pi) * kSigma / std::sqrt(static_cast<double>(count));  // E|N(0, σ²/n)|
      const double sigmas = d / (kSigma / std::sqrt(static_cast<double>(count)));
      worst_sigmas = std::max(worst_sigmas, sigmas);
      if (sigmas > 5.5) ++beyond_noise;
    }
  }
  std::size_t multiply_matched = 0;
  for (const auto& [key, g] : groups) multiply_matched += g.matched > 1 ? 1 : 0;

  // Raw scan points for comparison: their mean distance is ~0.8 σ.
  double sum_raw = 0;
  std::size_t n_raw = 0;
  for (std::size_t i = 0; i < s.scan.points.size(); i += 20) {
    const SurfaceMatch m = s.truth.closest(T_inv * s.scan.points[i], 1.0);
    if (m.found) sum_raw += m.distance_mm, ++n_raw;
  }
  const double mean_d = sum_d / static_cast<double>(surf.points.size() - not_found);
  const double expected_mean = sum_expected / static_cast<double>(surf.points.size() - not_found);
  const double mean_raw = sum_raw / static_cast<double>(n_raw);
  const double per_surfel = static_cast<double>(s.scan.points.size()) / static_cast<double>(surf.points.size());

  // Diagnosis of the mean offset: the voxel of a point is that of its noisy position, so where a
  // voxel boundary runs nearly parallel to a face (the faces are 4° off the grid's axes) it splits
  // the face's points there by the sign of their noise, and each part's mean is biased toward the
  // boundary. The same noise grouped by the noise-free positions' voxels shows the pure averaging.
  std::map<Key, std::pair<double, std::size_t>> clean;  // Σ noise along the face normal, count
  std::size_t moved = 0;
  for (std::size_t i = 0; i < s.scan.points.size(); ++i) {
    const int face = nearest_axis(s.cad_dense.normals[i]).first;
    const Vec3 exact = s.T_true * s.cad_dense.points[i];
    const Key k = key_of(exact, face);
    moved += k != key_of(s.scan.points[i], face) ? 1 : 0;
    auto& c = clean[k];
    c.first += (s.scan.points[i] - exact).dot(s.T_true.linear() * s.cad_dense.normals[i]);
    ++c.second;
  }
  double clean_sum = 0;
  for (const auto& [k, c] : clean) clean_sum += std::abs(c.first / static_cast<double>(c.second));
  const double clean_mean = clean_sum / static_cast<double>(clean.size());
  std::printf("  split by noise: %zu points (%.1f %%) in another voxel than their noise-free position; grouped by "
              "noise-free voxels: %zu surfels, mean offset %.4f mm\n",
              moved, 100.0 * static_cast<double>(moved) / static_cast<double>(s.scan.points.size()), clean.size(),
              clean_mean);
  std::printf("surfels: %zu from %zu points (%.2f per surfel, %zu with <= 2), voxel %.4f mm, reduce %.1f ms\n"
              "  normals: worst %.4f deg off a CAD axis, %zu beyond 2 deg\n"
              "  grouping: %zu (voxel, face) groups, %zu surfels unmatched, %zu wrong means, %zu groups matched twice\n"
              "  distance to CAD mesh: max %.4f mm (%.4f mm with >= 4 points), mean %.4f mm (noise alone: %.4f; raw "
              "points %.4f mm), worst %.2f sigma/sqrt(n), %zu not found\n",
              surf.points.size(), s.scan.points.size(), per_surfel, n_small, voxel, reduce_ms, worst_angle, off_axis,
              groups.size(), unmatched, wrong_mean, multiply_matched, max_d, max_d_n4, mean_d, expected_mean, mean_raw, worst_sigmas,
              not_found);

  EXPECT_EQ(off_axis, 0u) << "a surfel blends two faces (worst " << worst_angle << " deg off axis)";
  EXPECT_EQ(surf.points.size(), groups.size());
  EXPECT_EQ(unmatched, 0u);
  EXPECT_EQ(wrong_mean, 0u);
  EXPECT_EQ(multiply_matched, 0u);
  EXPECT_EQ(not_found, 0u);
  EXPECT_EQ(beyond_noise, 0u) << "worst " << worst_sigmas << " sigma/sqrt(n)";
  EXPECT_LT(max_d_n4, 0.12);
  EXPECT_LT(max_d, 5.5 * kSigma);  // a one-point surfel is one noisy point
  // The mean offset: averaged noise (E|N(0, σ²/n)| over the surfels' n; its own spread over ~10⁵
  // surfels is < 1 %), plus the split-voxel bias above (measured: ×1.24 of that, ×1.35 of the
  // noise-free grouping's). A blend or a wrong mean (a surfel pulled off its face) adds more.
  EXPECT_GT(mean_d, 0.95 * expected_mean);
  EXPECT_LT(mean_d, 1.5 * expected_mean);
  EXPECT_LT(mean_d, 1.5 * clean_mean);
  EXPECT_LT(mean_d, 0.6 * kSigma);
  EXPECT_LT(mean_d, 0.7 * mean_raw);  // a raw point's is 0.8 σ
  EXPECT_GE(per_surfel, 3.0);
  EXPECT_LE(per_surfel, 20.0);
}

TEST(SurfelReduction, ChunkedReductionGivesTheSameSurfelsInTheSameOrder) {
  // The merged per-chunk tables (used only above 8M points by default) against one table: the
  // same (voxel, bin) groups in the order of their first point, means equal up to the order of
  // the sums' additions.
  const DenseScene& s = scene();
  const geom::Aabb box = box_of(s.scan.points);
  const double voxel = s.surfels.surfel_mm();
  const geom::PointCloud one = detail::reduce_to_surfels(s.scan, box, voxel, 1);
  for (const unsigned chunks : {2u, 3u}) {
    const geom::PointCloud merged = detail::reduce_to_surfels(s.scan, box, voxel, chunks, 65536);
    ASSERT_EQ(merged.points.size(), one.points.size()) << chunks;
    double worst_point = 0, worst_normal = 0;
    for (std::size_t i = 0; i < one.points.size(); ++i) {
      worst_point = std::max(worst_point, (merged.points[i] - one.points[i]).norm());
      worst_normal = std::max(worst_normal, (merged.normals[i] - one.normals[i]).norm());
    }
    std::printf("%u chunks: %zu surfels, worst point %.3g mm, worst normal %.3g off one table's\n", chunks,
                merged.points.size(), worst_point, worst_normal);
    EXPECT_LT(worst_point, 1e-9) << chunks;
    EXPECT_LT(worst_normal, 1e-12) << chunks;
  }
}

TEST(SurfelReduction, FromCloudReducesOnlyADenseCloudWithNormals) {
  const DenseScene& s = scene();
  const geom::Aabb box = box_of(s.scan.points);
  const double asked = ScanSurfaceOptions{}.surfel_points;  // the default, as the scene's surface
  const double voxel = detail::surfel_voxel_mm(box, s.scan.points, asked);
  const std::size_t expected = detail::reduce_to_surfels(s.scan, box, voxel, 0).points.size();

  // Default options: the dense scan with normals is reduced; cloud() is still the scan as given.
  EXPECT_GT(s.surfels.surfel_count(), 0u);
  EXPECT_EQ(s.surfels.surfel_count(), expected);
  EXPECT_NEAR(s.surfels.surfel_mm(), voxel, 1e-12);
  const double per_surfel = static_cast<double>(s.scan.points.size()) / static_cast<double>(s.surfels.surfel_count());
  EXPECT_GE(per_surfel, 0.5 * asked);
  EXPECT_LE(per_surfel, 2.0 * asked);
  ASSERT_EQ(s.surfels.cloud().points.size(), s.scan.points.size());
  ASSERT_EQ(s.surfels.cloud().normals.size(), s.scan.normals.size());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < s.scan.points.size(); ++i)
    changed += (s.surfels.cloud().points[i] - s.scan.points[i]).norm() > 0 ||
                       (s.surfels.cloud().normals[i] - s.scan.normals[i]).norm() > 1e-15
                   ? 1
                   : 0;
  EXPECT_EQ(changed, 0u);

  // surfel_min_points = 0: never.
  EXPECT_EQ(s.points.surfel_count(), 0u);
  EXPECT_EQ(s.points.surfel_mm(), 0.0);
  EXPECT_EQ(s.points.cloud().points.size(), s.scan.points.size());
  // Below surfel_min_points (60k points): the points.
  EXPECT_EQ(s.sparse.surfel_count(), 0u);
  EXPECT_EQ(s.sparse.surfel_mm(), 0.0);
  // No normals: the points, however dense.
  geom::PointCloud bare;
  bare.points = s.scan.points;
  const ScanSurface no_normals = must(ScanSurface::from_cloud(bare));
  EXPECT_EQ(no_normals.surfel_count(), 0u);
  EXPECT_EQ(no_normals.surfel_mm(), 0.0);
  // A given voxel edge is used as given, and a coarser one gives fewer surfels.
  ScanSurfaceOptions coarse;
  coarse.surfel_mm = 2 * voxel;
  const ScanSurface big = must(ScanSurface::from_cloud(s.scan, coarse));
  EXPECT_EQ(big.surfel_mm(), 2 * voxel);
  EXPECT_GT(big.surfel_count(), 0u);
  EXPECT_LT(big.surfel_count(), s.surfels.surfel_count());
  std::printf("surfels: auto %zu (%.4f mm, %.2f points each, %.0f asked), at %.4f mm %zu; none: %zu / %zu / %zu\n",
              s.surfels.surfel_count(), s.surfels.surfel_mm(), per_surfel, asked, big.surfel_mm(), big.surfel_count(), s.points.surfel_count(),
              s.sparse.surfel_count(), no_normals.surfel_count());
}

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

// ---------------------------------------------------------------------------------------------
// 3. ICP on its default subsample of the sample recovers T on the dense scan, as ICP on the
// whole sample does, on surfels and on the raw points.

IcpOptions icp_options(IcpMethod m) {
  IcpOptions o;
  o.method = m;
  o.max_correspondence_mm = 30;  // the initial offset is ~20 mm
  o.max_iterations = 100;
  return o;
}

TEST(SurfelIcp, RecoversKnownTransformOnTheDenseScanFromASubsample) {
  const DenseScene& s = scene();
  ASSERT_GT(s.surfels.surfel_count(), 0u);
  ASSERT_EQ(s.points.surfel_count(), 0u);
  const IcpOptions defaults;
  ASSERT_GT(s.cad.points.size(), 2 * defaults.sample_points);  // the subsample is in use
  for (const IcpMethod method : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    const char* name = method == IcpMethod::point_to_plane ? "point_to_plane" : "symmetric";
    IcpOptions all = icp_options(method);
    all.sample_points = 0;
    const auto sub = register_icp(s.cad, s.surfels, Eigen::Isometry3d::Identity(), icp_options(method));
    const auto whole = register_icp(s.cad, s.surfels, Eigen::Isometry3d::Identity(), all);
    const auto raw = register_icp(s.cad, s.points, Eigen::Isometry3d::Identity(), icp_options(method));
    ASSERT_TRUE(sub) << sub.error().message;
    ASSERT_TRUE(whole) << whole.error().message;
    ASSERT_TRUE(raw) << raw.error().message;
    const auto [sdeg, smm] = pose_difference(sub->T_scan_cad, s.T_true);
    const auto [wdeg, wmm] = pose_difference(whole->T_scan_cad, s.T_true);
    const auto [rdeg, rmm] = pose_difference(raw->T_scan_cad, s.T_true);
    const auto [ddeg, dmm] = pose_difference(sub->T_scan_cad, whole->T_scan_cad);
    std::printf("[%s] surfels, %zu-point subsample: %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] surfels, whole sample (%zu):  %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] points (no surfels), %zu:     %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] subsample vs whole: %.5f deg %.5f mm\n",
                name, sub->sample_points, sdeg, smm, sub->iterations, to_string(sub->stop), sub->rmse_mm,
                sub->timing.total_ms, name, whole->sample_points, wdeg, wmm, whole->iterations, to_string(whole->stop),
                whole->rmse_mm, whole->timing.total_ms, name, raw->sample_points, rdeg, rmm, raw->iterations,
                to_string(raw->stop), raw->rmse_mm, raw->timing.total_ms, name, ddeg, dmm);
    // every k-th point of the sample: at most sample_points, more than half of it
    EXPECT_LE(sub->sample_points, defaults.sample_points) << name;
    EXPECT_GT(sub->sample_points, defaults.sample_points / 2) << name;
    EXPECT_EQ(whole->sample_points, s.cad.points.size()) << name;
    EXPECT_LE(sub->correspondences, sub->sample_points) << name;
    for (const auto* r : {&*sub, &*whole, &*raw}) {
      EXPECT_TRUE(r->converged) << name << ": " << r->stop_message;
      EXPECT_GT(r->fitness, 0.9) << name;
    }
    EXPECT_LT(sdeg, 0.05) << name;
    EXPECT_LT(smm, 0.05) << name;
    EXPECT_LT(wdeg, 0.05) << name;
    EXPECT_LT(wmm, 0.05) << name;
    EXPECT_LT(rdeg, 0.05) << name;
    EXPECT_LT(rmm, 0.05) << name;
    EXPECT_LT(ddeg, 0.01) << name;
    EXPECT_LT(dmm, 0.01) << name;
  }
}

// ---------------------------------------------------------------------------------------------
// 4. The global RMSE of the exact CAD sample at the true pose against the surfels is below the
// noise (each surfel averages ~8 points, its plane ~k surfels), and hints do not change it.

TEST(SurfelResiduals, GlobalRmseAtTheTruePoseIsBelowTheNoise) {
  const DenseScene& s = scene();
  const auto t0 = Clock::now();
  const auto r = surface_residuals(s.cad.points, s.T_true, s.surfels, {.gate_mm = 2});
  const double ms = ms_since(t0);
  ASSERT_TRUE(r) << r.error().message;
  const auto p = surface_residuals(s.cad.points, s.T_true, s.points, {.gate_mm = 2});
  ASSERT_TRUE(p) << p.error().message;
  std::printf("residuals at truth, surfels: rmse %.4f mean %.4f p95 %.4f max %.4f mm, coverage %.4f (%.1f ms); "
              "points: rmse %.4f, coverage %.4f\n",
              r->stats.rmse_mm, r->stats.mean_mm, r->stats.p95_mm, r->stats.max_mm, r->coverage, ms, p->stats.rmse_mm,
              p->coverage);
  EXPECT_LT(r->stats.rmse_mm, kSigma);
  EXPECT_GT(r->coverage, 0.9);
  // Each distance is the unhinted query's.
  std::size_t differ = 0;
  for (std::size_t i = 0; i < s.cad.points.size(); ++i) {
    const SurfaceMatch m = s.surfels.closest(s.T_true * s.cad.points[i], 2);
    const double d = r->distance_mm[i];
    if (m.found != !std::isnan(d) || (m.found && std::abs(m.distance_mm - d) > 1e-12)) ++differ;
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace seampath::registration
