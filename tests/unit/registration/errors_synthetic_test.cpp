// Bad input is an Error naming the field; no overlap is a result, not a crash.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

struct Fixture {
  geom::TriangleMesh mesh = test::plate_part();
  geom::PointCloud cad = test::visible_sample(mesh, Vec3(0.35, 0.45, -1), 3000, 1);
  ScanSurface scan = *ScanSurface::from_cloud(test::make_scan(cad, Eigen::Isometry3d::Identity(), 0.05, 2));
};
const Fixture& fx() {
  static const Fixture f;
  return f;
}

TEST(RegistrationErrors, EmptyAndTinyClouds) {
  const auto empty = register_icp(geom::PointCloud{}, fx().scan);
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().code, ErrorCode::empty_input);
  EXPECT_EQ(empty.error().field, "cad_sample.points");
  geom::PointCloud tiny;
  tiny.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const auto few = register_icp(tiny, fx().scan);
  ASSERT_FALSE(few);
  EXPECT_EQ(few.error().code, ErrorCode::too_few_points);
  const auto empty_scan = ScanSurface::from_cloud(geom::PointCloud{});
  ASSERT_FALSE(empty_scan);
  EXPECT_EQ(empty_scan.error().code, ErrorCode::empty_input);
  EXPECT_EQ(empty_scan.error().field, "scan.points");
  const auto tiny_scan = ScanSurface::from_cloud(tiny);
  ASSERT_FALSE(tiny_scan);
  EXPECT_EQ(tiny_scan.error().code, ErrorCode::too_few_points);
}

TEST(RegistrationErrors, NaNNamesThePoint) {
  geom::PointCloud bad = fx().cad;
  bad.points[5].y() = std::numeric_limits<double>::quiet_NaN();
  const auto r = register_icp(bad, fx().scan);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::non_finite);
  EXPECT_EQ(r.error().field, "cad_sample.points[5]");
  geom::PointCloud bad_scan = fx().scan.cloud();
  bad_scan.points[7].x() = std::numeric_limits<double>::infinity();
  const auto s = ScanSurface::from_cloud(bad_scan);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().field, "scan.points[7]");
}

TEST(RegistrationErrors, NonRigidInitialTransform) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() *= 1.01;  // a scale, not a rotation
  const auto r = register_icp(fx().cad, fx().scan, T);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::non_rigid_transform);
  EXPECT_EQ(r.error().field, "initial_transform");
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = Vec3(1, 1, -1).asDiagonal();  // a mirror: orthonormal, det −1
  EXPECT_EQ(register_icp(fx().cad, fx().scan, M).error().code, ErrorCode::non_rigid_transform);
  EXPECT_EQ(surface_residuals(fx().cad.points, T, fx().scan).error().field, "transform");
}

TEST(RegistrationErrors, NoOverlapIsAResult) {
  const Eigen::Isometry3d far = test::make_pose(Vec3::UnitZ(), 0, Vec3(1000, 0, 0));
  const auto r = register_icp(fx().cad, fx().scan, far);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stop, StopReason::no_overlap);
  EXPECT_FALSE(r->converged);
  EXPECT_EQ(r->fitness, 0);
  EXPECT_EQ(r->iterations, 0);
  EXPECT_NE(r->stop_message.find("no overlap"), std::string::npos);
  const auto g = surface_residuals(fx().cad.points, far, fx().scan);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->used, 0u);
  EXPECT_EQ(g->coverage, 0);
}

TEST(RegistrationErrors, UnitMismatchBothWays) {
  geom::PointCloud metres = fx().cad;
  for (auto& p : metres.points) p *= 1e-3;
  const auto r = register_icp(metres, fx().scan);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::unit_mismatch);
  EXPECT_EQ(r.error().field, "cad_sample");
  geom::PointCloud huge = fx().cad;
  for (auto& p : huge.points) p *= 1e3;
  EXPECT_EQ(register_icp(huge, fx().scan).error().code, ErrorCode::unit_mismatch);
}

TEST(RegistrationErrors, SymmetricNeedsNormalsAndOptionsAreChecked) {
  geom::PointCloud bare;
  bare.points = fx().cad.points;
  IcpOptions o;
  o.method = IcpMethod::symmetric;
  EXPECT_EQ(register_icp(bare, fx().scan, Eigen::Isometry3d::Identity(), o).error().code, ErrorCode::missing_normals);
  IcpOptions bad;
  bad.max_correspondence_mm = -1;
  const auto r = register_icp(fx().cad, fx().scan, Eigen::Isometry3d::Identity(), bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_options);
  EXPECT_EQ(r.error().field, "max_correspondence_mm");
}

}  // namespace
}  // namespace seampath::registration
