// Simulator against the forward model of DESIGN.md §4 (issue 4).
#include "seampath/scan/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace seampath::scan;

Calibration calib() { return example_calibration(); }

TEST(Simulator, PlaneHasTrueDepthAndStripesOnTheirRows) {
  Calibration c = calib();
  c.v0 = 512;  // puts stripe rows at d = 400 on pixel centres
  SimulationOptions o;
  const SimulatedScan s = simulate(plane_mesh(0, -500, 500, -500, 500), c, o);
  ASSERT_EQ(s.image.size(), std::size_t(c.width) * c.height);
  for (int r = 0; r < c.height; r += 97) {
    for (int col = 0; col < c.width; col += 101) {
      EXPECT_NEAR(s.depth[s.index(r, col)], 400, 1e-6);
      EXPECT_NEAR(s.point_S[s.index(r, col)].x(), 0, 1e-6);
      const auto img = project(c, s.point_S[s.index(r, col)]);
      EXPECT_NEAR(img.v, r - c.v0, 1e-6);
      EXPECT_NEAR(img.h, col - c.h0, 1e-6);
    }
  }
  // Stripe 40 at d = 400 falls on a pixel centre row: full amplitude there, ambient between.
  const double row = stripe_row(c, 40, 400) + c.v0;
  ASSERT_NEAR(row, std::round(row), 1e-9);
  EXPECT_EQ(s.image[s.index(int(row), 300)], 210);
  EXPECT_EQ(s.image[s.index(int(row) + 7, 300)], 10);
  // Above stripe n_max there is no light plane: ambient only.
  EXPECT_EQ(s.image[s.index(int(stripe_row(c, 72, 400) + c.v0), 300)], 10);
}

TEST(Simulator, ProjectorShadowIsDark) {
  const Calibration c = calib();
  // A slab between the projector and the plane, out of the camera's view of the checked pixel.
  auto scene = plane_mesh(0, -500, 500, -500, 500);
  const auto blocker = box_mesh({100, -20, 35}, {110, 20, 55});
  const auto base = int(scene.vertices.size());
  for (const auto& v : blocker.vertices) scene.vertices.push_back(v);
  for (const auto& t : blocker.triangles) scene.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  const SimulatedScan s = simulate(scene, c, {});
  // The plane point (0, 0, 60) is shadowed (the projector sees it through the blocker).
  const auto img = project(c, {0, 0, 60});
  const std::size_t i = s.index(int(std::lround(img.v + c.v0)), int(std::lround(img.h + c.h0)));
  EXPECT_NEAR(s.depth[i], 400, 0.5);
  EXPECT_EQ(s.lit[i], 0);
  EXPECT_EQ(s.image[i], 10);
}

TEST(Simulator, NoHitIsNaNAndNoiseIsSeeded) {
  const Calibration c = calib();
  SimulationOptions o;
  o.noise_sigma = 3, o.seed = 7;
  const SimulatedScan a = simulate(plane_mesh(0, -10, 10, -10, 10), c, o), b = simulate(plane_mesh(0, -10, 10, -10, 10), c, o);
  EXPECT_EQ(a.image, b.image);
  EXPECT_TRUE(std::isnan(a.depth[a.index(0, 0)]));
}

}  // namespace
