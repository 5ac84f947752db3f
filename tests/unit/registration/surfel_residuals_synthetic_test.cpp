// The global RMSE against surfels (residuals.hpp), on the dense scene of surfel_scene.hpp.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "seampath/registration/residuals.hpp"
#include "surfel_scene.hpp"

namespace seampath::registration {
namespace {

using namespace test;  // the dense scene (surfel_scene.hpp) and the parts (synthetic_parts.hpp)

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
