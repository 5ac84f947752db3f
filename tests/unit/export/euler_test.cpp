// ZYX angles (KUKA A, B, C; FANUC R, P, W): exact for all rotations, defined at B = ±90°.
#include <gtest/gtest.h>

#include <random>

#include "export_fixture.hpp"
#include "seampath/export/euler.hpp"

namespace seampath::programs {
namespace {

Eigen::Matrix3d zyx(double a, double b, double c) {  // the definition, written out for the test
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c), sc = std::sin(c);
  Eigen::Matrix3d Rz, Ry, Rx;
  Rz << ca, -sa, 0, sa, ca, 0, 0, 0, 1;
  Ry << cb, 0, sb, 0, 1, 0, -sb, 0, cb;
  Rx << 1, 0, 0, 0, cc, -sc, 0, sc, cc;
  return Rz * Ry * Rx;
}

TEST(ZyxAngles, KnownAnglesComeBack) {
  const ZyxAngles e = zyx_from_rotation(zyx(0.3, -0.4, 2.5));
  EXPECT_NEAR(e.a, 0.3, 1e-12);
  EXPECT_NEAR(e.b, -0.4, 1e-12);
  EXPECT_NEAR(e.c, 2.5, 1e-12);
}

TEST(ZyxAngles, AtTheSingularityATakesZeroAndCTheRest) {
  // B = +90°: only A − C is defined; R = Rz(A)·Ry(90°)·Rx(C) = Ry(90°)·Rx(C − A).
  for (double b : {M_PI / 2, -M_PI / 2}) {
    const Eigen::Matrix3d R = zyx(0.7, b, -0.2);
    const ZyxAngles e = zyx_from_rotation(R);
    EXPECT_EQ(e.a, 0.0);
    EXPECT_NEAR(e.b, b, 1e-12);
    EXPECT_LT(testing::rotation_distance(zyx(e.a, e.b, e.c), R), 1e-12);
  }
}

TEST(ZyxAngles, ExactNextToTheSingularity) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double worst = 0;
  for (double delta = 1e-15; delta < 1e-1; delta *= 10) {
    for (int i = 0; i < 100; ++i) {
      for (double b : {M_PI / 2 - delta, -M_PI / 2 + delta}) {
        const Eigen::Matrix3d R = zyx(angle(rng), b, angle(rng));
        const ZyxAngles e = zyx_from_rotation(R);
        worst = std::max(worst, testing::rotation_distance(rotation_from_zyx(e), R));
        EXPECT_LE(std::abs(e.b), M_PI / 2);
      }
    }
  }
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace seampath::programs
