// A sparse stripe scan is not penalised for the gaps between its stripes (issue 5 step 2):
// distances go to the local plane, not to the nearest scan point.
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "seampath/registration/control_points.hpp"
#include "seampath/registration/residuals.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// Stripes along x every 3 mm in y, a point every 0.3 mm along each, σ = 0.02 mm, on z = 0.
geom::PointCloud stripes(bool with_normals) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0, 0.02);
  geom::PointCloud c;
  for (double y = 0; y <= 99; y += 3)
    for (double x = 0; x <= 99; x += 0.3) {
      c.points.emplace_back(x + N(rng), y + N(rng), N(rng));
      if (with_normals) c.normals.push_back(Vec3::UnitZ());
    }
  return c;
}

class StripeScan : public ::testing::TestWithParam<bool> {};

TEST_P(StripeScan, ResidualsIgnoreTheGapsBetweenStripes) {
  const geom::PointCloud scan = stripes(GetParam());
  const auto surface = ScanSurface::from_cloud(scan, {.max_lateral_mm = 3});
  ASSERT_TRUE(surface);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> U(10, 90);
  std::vector<Vec3> cad;
  for (int k = 0; k < 5000; ++k) cad.emplace_back(U(rng), U(rng), 0);
  const auto r = surface_residuals(cad, Eigen::Isometry3d::Identity(), *surface, {.gate_mm = 5});
  ASSERT_TRUE(r);
  // What a point-to-nearest-point distance would say (brute force over the scan).
  double sum2 = 0;
  for (const Vec3& p : cad) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : scan.points) best = std::min(best, (p - q).squaredNorm());
    sum2 += best;
  }
  const double nearest_rmse = std::sqrt(sum2 / static_cast<double>(cad.size()));
  std::printf("stripe scan (%s normals): to local planes rmse %.4f mm (p95 %.4f), to nearest points %.3f mm; coverage %.3f\n",
              GetParam() ? "with" : "without", r->stats.rmse_mm, r->stats.p95_mm, nearest_rmse, r->coverage);
  EXPECT_LT(r->stats.rmse_mm, 0.03);
  EXPECT_GT(nearest_rmse, 0.5);
  EXPECT_EQ(r->excluded, 0u);
}

// A control point whose approach line falls between two stripes still lands on the surface.
TEST_P(StripeScan, ControlPointBetweenStripes) {
  const auto surface = ScanSurface::from_cloud(stripes(GetParam()), {.max_lateral_mm = 3});
  ASSERT_TRUE(surface);
  const geom::Vec3 u = geom::Vec3(0.3, 0, -1).normalized();
  // 1.5 mm before the plane along u, midway between the stripes y = 48 and y = 51.
  const geom::Vec3 p2 = geom::Vec3(50, 49.5, 0) - 1.5 * u;
  const std::vector<path::ControlPointInput> in{{p2 - 30 * u, p2}};
  const auto cps = path::build_path(in, {});
  ASSERT_TRUE(cps);
  const auto moved = translate_control_points(*cps, Eigen::Isometry3d::Identity(), *surface);
  ASSERT_TRUE(moved);
  std::printf("between stripes (%s normals): deviation %.4f mm\n", GetParam() ? "with" : "without", (*moved)[0].deviation_mm);
  ASSERT_FALSE((*moved)[0].missed);
  // σ = 0.02 mm noise averaged over the ~25 points of two stripes near the line: ±0.02.
  EXPECT_NEAR((*moved)[0].deviation_mm, 1.5, 0.02);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutNormals, StripeScan, ::testing::Values(true, false));

// Stripes 20 mm apart on z = 0 whose points carry normals tilted `tilt_deg` about x, their own
// direction (a stripe
// scan's guess where its neighbours across lie on another face), against a CAD sample of the
// plane with its true normal, 0.5–9.5 mm beside the stripes: the registered CAD lies exactly on
// the scanned plane, so every residual is the points' noise (σ 0.02 mm).
double tilted_normals_rmse(double tilt_deg) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N(0, 0.02);
  const double t = tilt_deg * M_PI / 180;
  geom::PointCloud scan;
  for (double y = 0; y <= 100; y += 20)
    for (double x = 0; x <= 100; x += 0.3) {
      scan.points.emplace_back(x, y + N(rng), N(rng));
      scan.normals.emplace_back(0, -std::sin(t), std::cos(t));
    }
  const auto surface = ScanSurface::from_cloud(scan, {.max_lateral_mm = 12});
  EXPECT_TRUE(surface);
  std::vector<Vec3> cad, normals;
  for (double x = 10; x <= 90; x += 1.7)
    for (double y = 20.5; y < 30; y += 1) cad.emplace_back(x, y, 0), normals.push_back(Vec3::UnitZ());
  const auto r = surface_residuals(cad, Eigen::Isometry3d::Identity(), *surface, {.gate_mm = 12}, normals);
  EXPECT_TRUE(r);
  std::printf("scan normals tilted %.0f°: rmse %.4f mm over %zu samples\n", tilt_deg, r->stats.rmse_mm, r->used);
  EXPECT_EQ(r->excluded, 0u);
  return r->stats.rmse_mm;
}

// A scan plane tilted 40° from the CAD's would put a sample 5 mm beside the stripe 3 mm off; the
// nearest scan points' distance from the CAD's tangent plane says 0.02. Within 15° the plane is
// trusted (it averages its points' noise) near its points: tilted 10°, a sample d mm beside its
// stripe is d·sin 10° from it where d ≤ 2 mm (0.5 and 1.5 here); farther beside (d = 2.5 … 9.5),
// between stripes, a few degrees of tilt times d would count as the CAD's, and the nearest
// points' own offset (0 here) is used. The RMS over the ten samples across is that of those.
TEST(Residuals, ScanNormalsFarFromTheCadsDoNotMakeTheFitLookWorse) {
  EXPECT_LT(tilted_normals_rmse(40), 0.05);
  EXPECT_LT(tilted_normals_rmse(0), 0.05);
  double sum2 = 0;
  int n = 0;
  for (double d = 0.5; d < 10; d += 1) sum2 += d <= 2 ? std::pow(d * std::sin(10 * M_PI / 180), 2) : 0, ++n;
  EXPECT_NEAR(tilted_normals_rmse(10), std::sqrt(sum2 / n), 0.01);
}

}  // namespace
}  // namespace seampath::registration
