// Equation 7 against the forward model of DESIGN.md §4, on random points (issue 4, unit tests).
#include "seampath/scan/scanner_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using seampath::scan::Calibration;

Calibration example() {
  Calibration c;
  c.Ds = 150, c.Dp = 400, c.W = 4, c.P = 1.0 / 1400;
  c.v0 = 511.5, c.h0 = 639.5, c.width = 1280, c.height = 1024;
  c.n_min = -40, c.n_max = 40;
  c.depth_range_mm = {300, 500};
  return c;
}

TEST(ScannerModel, EquationSevenInvertsTheForwardModel) {
  const Calibration c = example();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-150, 80), y(-120, 120), z(-60, 160);
  for (int i = 0; i < 1000; ++i) {
    const seampath::geom::Vec3 p(x(rng), y(rng), z(rng));
    const auto img = seampath::scan::project(c, p);
    const auto back = seampath::scan::triangulate(c, img.v, img.h, img.n);
    ASSERT_TRUE(back);
    EXPECT_NEAR((*back - p).norm(), 0, 1e-9) << p.transpose();
  }
}

TEST(ScannerModel, PointOnALightPlaneHasItsIndexAndRow) {
  const Calibration c = example();
  // Stripe n = 7 at depth d = 400 (x = 0): z = W·n·d/Dp = 28; the row of stripe 7 at that depth.
  const seampath::geom::Vec3 p(0, 10, 28);
  const auto img = seampath::scan::project(c, p);
  EXPECT_NEAR(img.n, 7, 1e-12);
  EXPECT_NEAR(img.v, seampath::scan::stripe_row(c, 7, 400), 1e-9);
  EXPECT_NEAR(img.v, (150.0 - 28.0) * 1400 / 400, 1e-9);
  EXPECT_NEAR(img.h, 10.0 * 1400 / 400, 1e-9);
}

TEST(ScannerModel, CandidateIndicesCoverTheDepthRange) {
  Calibration c = example();
  const double v = seampath::scan::stripe_row(c, 5, 420);
  const auto [first, last] = seampath::scan::candidate_indices(c, v);
  EXPECT_LE(first, 5);
  EXPECT_GE(last, 5);
  // A narrow depth range around 420 leaves only n = 5.
  c.depth_range_mm = {418, 422};
  EXPECT_EQ(seampath::scan::candidate_indices(c, v), std::make_pair(5, 5));
}

TEST(ScannerModel, ValidationNamesTheField) {
  Calibration c = example();
  EXPECT_FALSE(seampath::scan::validate(c));
  c.Dp = 0;
  ASSERT_TRUE(seampath::scan::validate(c));
  EXPECT_EQ(seampath::scan::validate(c)->pointer, "/Dp");
  c = example();
  c.n_min = 5, c.n_max = 4;
  EXPECT_EQ(seampath::scan::validate(c)->pointer, "/n_max");
  c = example();
  // So close that every stripe row lies below the image: v ≥ Ds/(P·d) − W·n_max/(P·Dp) = 10,500 − 560.
  c.depth_range_mm = {10, 20};
  ASSERT_TRUE(seampath::scan::validate(c));
  EXPECT_EQ(seampath::scan::validate(c)->pointer, "/depth_range_mm");
}

}  // namespace
