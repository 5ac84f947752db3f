// Tool frames (DESIGN.md §3): hand-computed frames and angles, invariants, every error with its index.
#include "seampath/path/tool_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace seampath::path {
namespace {

using geom::Vec3;
constexpr double kDeg = std::numbers::pi / 180;

tl::expected<std::vector<path::ControlPointFrames>, path::PathError> path(const std::vector<path::ControlPointInput>& pts,
                                                              path::PathOptions opt = {}) {
  return path::build_path(pts, opt);
}

TEST(ToolFrames, HandComputedFrameQuaternionAndAngles) {
  // u = (0,0,-10) → x = -z; q = (10,0,0) → y = +x; z = x × y = -y.
  const auto r = path({{{0, 0, 10}, {0, 0, 0}}, {{10, 0, 10}, {10, 0, 0}}});
  ASSERT_TRUE(r.has_value());
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, 0, 0, -1, -1, 0, 0;  // columns (0,0,-1), (1,0,0), (0,-1,0)
  EXPECT_TRUE((*r)[0].frame.rotation.isApprox(expected, 1e-15));
  // trace 0 → w = 1/2; (x, y, z) = (R21 − R12, R02 − R20, R10 − R01) / (4w) = (1/2, 1/2, −1/2).
  const auto& q = (*r)[0].frame.quaternion;
  EXPECT_NEAR(q.w(), 0.5, 1e-15);
  EXPECT_NEAR(q.x(), 0.5, 1e-15);
  EXPECT_NEAR(q.y(), 0.5, 1e-15);
  EXPECT_NEAR(q.z(), -0.5, 1e-15);
  // R(1,0) = sin φ = 0; θ = atan2(R20, R00) = atan2(−1, 0) = −90°; then Rx(β) = Ry(−90°)·R gives β = 90°.
  const auto& a = (*r)[0].frame.angles;
  EXPECT_NEAR(a.theta, -90 * kDeg, 1e-12);
  EXPECT_NEAR(a.phi, 0, 1e-12);
  EXPECT_NEAR(a.beta, 90 * kDeg, 1e-12);
}

TEST(ToolFrames, ThirtyDegreesThetaIsMinusThirtyAboutY) {
  const Eigen::Matrix3d R = path::rotation_from_angles({30 * kDeg, 0, 0});
  const double c = std::cos(30 * kDeg), s = std::sin(30 * kDeg);
  Eigen::Matrix3d expected;  // Ry(−30°) = [c 0 −s; 0 1 0; s 0 c]
  expected << c, 0, -s, 0, 1, 0, s, 0, c;
  EXPECT_TRUE(R.isApprox(expected, 1e-15));
}

TEST(ToolFrames, SinPhiIsR10) {
  const Eigen::Matrix3d R = path::rotation_from_angles({0.4, 0.7, -1.1});
  EXPECT_NEAR(R(1, 0), std::sin(0.7), 1e-15);
  EXPECT_NEAR(R(0, 0), std::cos(0.4) * std::cos(0.7), 1e-15);  // cθ·cφ
  EXPECT_NEAR(R(1, 2), -std::cos(0.7) * std::sin(-1.1), 1e-15);  // −cφ·sβ
}

TEST(ToolFrames, AnglesRoundTripOnRandomRotations) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    const path::PaperAngles a = path::angles_from_rotation(R);
    EXPECT_LE(std::abs(a.phi), std::numbers::pi / 2);
    EXPECT_LT((path::rotation_from_angles(a) - R).cwiseAbs().maxCoeff(), 1e-9) << "rotation " << i;
  }
}

TEST(ToolFrames, GimbalPutsBetaToZero) {
  // φ = +90°: only θ − β is defined (0.3 − 0.2); φ = −90°: only θ + β (0.3 + 0.2).
  for (const auto& [phi, theta] : {std::pair{90.0, 0.1}, std::pair{-90.0, 0.5}}) {
    const Eigen::Matrix3d R = path::rotation_from_angles({0.3, phi * kDeg, 0.2});
    const path::PaperAngles a = path::angles_from_rotation(R);
    EXPECT_EQ(a.beta, 0);
    EXPECT_NEAR(a.phi, phi * kDeg, 1e-12);
    EXPECT_NEAR(a.theta, theta, 1e-12);
    EXPECT_LT((path::rotation_from_angles(a) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ToolFrames, FramesAreOrthonormalAlongUAndInTheUQPlane) {
  const std::vector<path::ControlPointInput> pts = {
      {{0, 0, 50}, {1, 2, 0}}, {{30, 5, 52}, {28, 9, 3}}, {{60, -4, 47}, {63, -1, -2}}, {{85, 10, 55}, {80, 14, 1}}};
  const auto r = path(pts);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->size(), pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto& cp = (*r)[k];
    const Eigen::Matrix3d& R = cp.frame.rotation;
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
    EXPECT_TRUE(cp.u.isApprox(pts[k].p2 - pts[k].p1));
    EXPECT_LT(R.col(0).cross(cp.u.normalized()).norm(), 1e-12);  // x ∥ u, same sense
    EXPECT_GT(R.col(0).dot(cp.u), 0);
    const Vec3 q = k + 1 < pts.size() ? Vec3(pts[k + 1].p1 - pts[k].p1) : Vec3(pts[k].p1 - pts[k - 1].p1);
    EXPECT_TRUE(cp.q.isApprox(q, 1e-15)) << "point " << k;  // the last point reuses the previous q
    EXPECT_LT(std::abs(R.col(2).dot(q.normalized())), 1e-12);  // y in the (u, q) plane ⇔ z ⟂ q
    EXPECT_GT(R.col(1).dot(q), 0);
    EXPECT_GE(cp.frame.quaternion.w(), 0);
    EXPECT_TRUE(cp.frame.quaternion.toRotationMatrix().isApprox(R, 1e-12));
    EXPECT_TRUE(path::rotation_from_angles(cp.frame.angles).isApprox(R, 1e-12));
    EXPECT_EQ(cp.approach, pts[k].p1);  // bbox mode
    EXPECT_EQ(cp.retreat, pts[k].p1);
    EXPECT_EQ(cp.weld, pts[k].p2);
  }
  // The last two points share q but not u, so their y still differ.
  EXPECT_EQ((*r)[3].q, (*r)[2].q);
}

TEST(ToolFrames, OffsetModePutsApproachAndRetreatBehindTheWeldPoint) {
  const auto r = path({{{0, 0, 100}, {0, 0, 20}}, {{10, 0, 100}, {10, 0, 20}}}, {path::ApproachMode::offset, 30});
  ASSERT_TRUE(r.has_value());
  for (int k = 0; k < 2; ++k) {  // x = (0,0,−1): p2 − 30·x = p2 + (0,0,30)
    const Vec3 p2(10.0 * k, 0, 20);
    EXPECT_TRUE((*r)[k].approach.isApprox(Vec3(10.0 * k, 0, 50), 1e-15));
    EXPECT_EQ((*r)[k].retreat, (*r)[k].approach);
    EXPECT_EQ((*r)[k].weld, p2);
  }
}

TEST(ToolFrames, SinglePointTakesTheLeastAlignedBaseAxis) {
  const auto r = path({{{0, 0, 5}, {0, 0, 0}}});  // x = −z; |x| = (0,0,1): first least-aligned axis = +x
  ASSERT_TRUE(r.has_value());
  const Eigen::Matrix3d& R = (*r)[0].frame.rotation;
  EXPECT_TRUE(R.col(0).isApprox(Vec3(0, 0, -1)));
  EXPECT_TRUE(R.col(1).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(R.col(2).isApprox(Vec3(0, -1, 0)));
  EXPECT_EQ((*r)[0].q, Vec3(1, 0, 0));
}

void expect_error(const std::vector<path::ControlPointInput>& pts, path::PathErrorCode code, std::size_t index) {
  const auto r = path(pts);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, code);
  EXPECT_EQ(r.error().index, index);
  EXPECT_FALSE(r.error().message.empty());
}

TEST(ToolFrames, ErrorsNameTheOffendingPoint) {
  expect_error({}, path::PathErrorCode::no_points, 0);
  expect_error({{{0, 0, 9}, {0, 0, 0}}, {{5, 0, 9}, {5, 0, 0}}, {{7, 0, 0}, {7, 0, 0}}}, path::PathErrorCode::zero_approach, 2);
  // p1 of points 1 and 2 coincide: the second of the two (index 2) is reported.
  expect_error({{{0, 0, 9}, {0, 0, 0}}, {{5, 0, 9}, {5, 0, 0}}, {{5, 0, 9}, {6, 0, 0}}, {{9, 0, 9}, {9, 0, 0}}},
               path::PathErrorCode::duplicate_p1, 2);
  // Point 1: u = (10, 0, 0) and q = (10, 0, 0).
  expect_error({{{0, 0, 9}, {0, 0, 0}}, {{5, 0, 9}, {15, 0, 9}}, {{15, 0, 9}, {15, 0, 0}}},
               path::PathErrorCode::q_parallel_to_u, 1);
  // The last point: its own u is parallel to the reused q.
  expect_error({{{0, 0, 9}, {0, 0, 0}}, {{5, 0, 9}, {8, 0, 9}}}, path::PathErrorCode::q_parallel_to_u, 1);
}

}  // namespace
}  // namespace seampath::path
