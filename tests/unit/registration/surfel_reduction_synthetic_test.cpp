// Dense scans reduced to surfels (the private reduction of src/surfels.hpp and ScanSurface's
// choice of it), on the dense scene of surfel_scene.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "seampath/registration/scan_surface.hpp"
#include "surfel_scene.hpp"
#include "surfels.hpp"

namespace seampath::registration {
namespace {

using namespace test;  // the dense scene (surfel_scene.hpp) and the parts (synthetic_parts.hpp)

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

}  // namespace
}  // namespace seampath::registration
