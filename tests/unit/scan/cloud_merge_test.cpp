// Normals, voxel averaging and patch merge (with and without ICP) on synthetic clouds with
// known answers, and on PCL's bunny pair with its known transform.
#include "seampath/cloud/downsample.hpp"
#include "seampath/scan/cloud_merge.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "seampath/cloud/cloud_io.hpp"

namespace seampath::scan {
namespace {

// n×n points on the plane z = height, spacing `step`, starting at (x0, x0).
geom::PointCloud plane_grid(int n, double step, double x0, double height) {
  geom::PointCloud c;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) c.points.emplace_back(x0 + i * step, x0 + j * step, height);
  }
  return c;
}

TEST(CloudNormals, PlaneNormalsFaceTheViewpoint) {
  geom::PointCloud c = plane_grid(20, 1.0, -10.0, 0.0);
  cloud::estimate_normals(c, {.k_neighbours = 12, .viewpoint = {3, -4, 200}});
  ASSERT_TRUE(c.has_normals());
  for (const geom::Vec3& n : c.normals) EXPECT_NEAR((n - geom::Vec3(0, 0, 1)).norm(), 0.0, 1e-9);
  cloud::estimate_normals(c, {.k_neighbours = 12, .viewpoint = {0, 0, -50}});
  for (const geom::Vec3& n : c.normals) EXPECT_NEAR((n - geom::Vec3(0, 0, -1)).norm(), 0.0, 1e-9);
}

TEST(CloudVoxel, DenseTenByTenGridAtOneMillimetre) {
  // 0.1 mm spacing over [0.05, 9.95]²: every 1 mm voxel of the 10 × 10 mm square holds 100 points.
  geom::PointCloud c = plane_grid(100, 0.1, 0.05, 0.0);
  c.normals.assign(c.points.size(), geom::Vec3(0, 0, 1));
  const geom::PointCloud d = cloud::voxel_downsample(c, 1.0);
  EXPECT_EQ(d.points.size(), 100u);
  ASSERT_TRUE(d.has_normals());
  for (std::size_t i = 0; i < d.points.size(); ++i) {
    // Each average is a voxel centre, (k + 0.5) mm.
    const geom::Vec3 frac = (d.points[i].array() - d.points[i].array().floor()).matrix();
    EXPECT_NEAR(frac.x(), 0.5, 1e-9);
    EXPECT_NEAR(frac.y(), 0.5, 1e-9);
    EXPECT_NEAR((d.normals[i] - geom::Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  }
}

// Coordinates whose voxel index leaves int64 (a bad file, not a scan) must still land in voxels
// of their own side: ±1e30 averaged together would invent a point at the origin.
TEST(CloudVoxel, FarOutPointsDoNotMergeAcrossTheOrigin) {
  geom::PointCloud c;
  c.points = {{1e30, 0, 0}, {-1e30, 0, 0}, {0.5, 0.5, 0.5}};
  const geom::PointCloud d = cloud::voxel_downsample(c, 1.0);
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(d.points[0].x(), 1e30);
  EXPECT_EQ(d.points[1].x(), -1e30);
  EXPECT_EQ(d.points[2], geom::Vec3(0.5, 0.5, 0.5));
}

// Two copies of one plane patch (sensor 100 mm above it, at the patch origin); the second pose is
// off by 2 mm along the plane normal. ICP must find the −2 mm correction. Only the normal
// component is observable on a plane, so only it (and a small rotation) is required.
TEST(CloudMerge, IcpRecoversTwoMillimetreOffsetOfPlanePatch) {
  const geom::PointCloud patch = plane_grid(41, 1.0, -20.0, 100.0);
  const Eigen::Isometry3d T_base_a = Eigen::Translation3d(400, -200, 50) *
                                     Eigen::AngleAxisd(0.3, geom::Vec3(1, 2, 0).normalized());
  const geom::Vec3 normal_base = T_base_a.linear() * geom::Vec3::UnitZ();
  const Eigen::Isometry3d T_base_b = Eigen::Translation3d(2.0 * normal_base) * T_base_a;
  MergeOptions opt;
  opt.refine_icp = true;
  opt.voxel_mm = 0;
  const MergeResult r = merge({{patch, T_base_a}, {patch, T_base_b}}, opt);
  ASSERT_EQ(r.patches.size(), 2u);
  EXPECT_FALSE(r.patches[0].refined);
  ASSERT_TRUE(r.patches[1].converged);
  const Eigen::Isometry3d& C = r.patches[1].correction;
  // The correction moves a point of patch b by C·p − p; on the plane that is −2 mm along n.
  const geom::Vec3 p = T_base_b * geom::Vec3(0, 0, 100);
  EXPECT_NEAR((C * p - p).dot(normal_base), -2.0, 0.1);
  // GICP also holds the unobservable in-plane pose instead of drifting.
  EXPECT_LT((C * p - p + 2.0 * normal_base).norm(), 0.1);
  EXPECT_LT(Eigen::AngleAxisd(C.linear()).angle(), 1e-3);
  EXPECT_LT(r.patches[1].fitness_mm2, 0.01);
  EXPECT_EQ(r.cloud.points.size(), 2 * patch.points.size());
  ASSERT_TRUE(r.cloud.has_normals());
}

TEST(CloudMerge, WithoutIcpPosesAreAppliedAsGiven) {
  geom::PointCloud patch = plane_grid(5, 1.0, 0.0, 10.0);
  const Eigen::Isometry3d T(Eigen::Translation3d(1, 2, 3));
  const MergeResult r = merge(
      {{patch, T}}, MergeOptions{.voxel_mm = 0, .refine_icp = false, .icp = {}, .normals = {}});
  ASSERT_EQ(r.cloud.points.size(), patch.points.size());
  EXPECT_EQ(r.cloud.points[0], geom::Vec3(1, 2, 13));
  EXPECT_NEAR((r.cloud.normals[0] - geom::Vec3(0, 0, -1)).norm(), 0.0, 1e-9);  // towards sensor
  EXPECT_TRUE(r.patches[0].correction.isApprox(Eigen::Isometry3d::Identity()));
}

geom::PointCloud read_data(const std::string& relative) {
  std::ifstream in(std::string(SEAMPATH_DATA_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  auto r = cloud::read_cloud(s.str(), cloud::CloudFormat::detect, 1000.0);
  EXPECT_TRUE(r.has_value()) << relative;
  return r ? r->cloud : geom::PointCloud{};
}

// RMS nearest-neighbour distance from each point of `probe` to `reference`, over the overlap
// (points with a neighbour within gate_mm); brute force, as a reference implementation.
struct Overlap {
  std::size_t count = 0;
  double rms_mm = 0;
};
Overlap rms_nn(const std::vector<geom::Vec3>& probe, const std::vector<geom::Vec3>& reference,
               double gate_mm) {
  Overlap o;
  double sum = 0;
  for (const geom::Vec3& q : probe) {
    double best = std::numeric_limits<double>::infinity();
    for (const geom::Vec3& p : reference) best = std::min(best, (p - q).squaredNorm());
    if (best > gate_mm * gate_mm) continue;
    ++o.count;
    sum += best;
  }
  o.rms_mm = o.count ? std::sqrt(sum / static_cast<double>(o.count)) : 0;
  return o;
}

// bun0 and bun4 are PCL's sparse (≈ 4 mm spacing) subsamples, too coarse for sub-millimetre
// point-to-point distances between them; the overlap is therefore measured against the dense
// Stanford bun000 scan, which bun0 was taken from and which shares its frame (data README).
TEST(CloudMerge, PclBunnyPairWithTruthOverlaps) {
  const geom::PointCloud bun0 = read_data("pcl_bunny/bun0.pcd");
  const geom::PointCloud bun4 = read_data("pcl_bunny/bun4.pcd");
  const geom::PointCloud bun000 = read_data("bunny/bun000.ply");
  ASSERT_EQ(bun0.points.size(), 397u);
  ASSERT_EQ(bun4.points.size(), 361u);
  Eigen::Matrix4d m;
  m << 0.826350588, -0.010600376, 0.563056248, -52.021100,  //
      0.004136681, 0.999910111, 0.012753743, -0.383981,     //
      -0.563140830, -0.008209879, 0.826320158, -10.922300,  //
      0, 0, 0, 1;
  const Eigen::Isometry3d T_bun0_bun4(m);
  MergeOptions opt;
  opt.voxel_mm = 0;  // keeps the patches' points, in patch order
  const MergeResult r = merge({{bun0, Eigen::Isometry3d::Identity()}, {bun4, T_bun0_bun4}}, opt);
  ASSERT_EQ(r.cloud.points.size(), 397u + 361u);
  const std::vector<geom::Vec3> bun4_in_base(r.cloud.points.begin() + 397, r.cloud.points.end());
  const Overlap dense = rms_nn(bun4_in_base, bun000.points, 5.0);
  EXPECT_GT(dense.count, 200u);  // most of bun4 is seen in bun000 too
  EXPECT_LT(dense.rms_mm, 1.0);
  // Control: bun4 left in its own frame overlaps bun000 far less (76 points at 2.7 mm RMS).
  const Overlap unposed = rms_nn(bun4.points, bun000.points, 5.0);
  EXPECT_LT(unposed.count, dense.count / 2);

  // ICP started from the truth must stay near it (Stanford's truth is good to ≈ 0.5 mm).
  opt.refine_icp = true;
  const MergeResult refined =
      merge({{bun0, Eigen::Isometry3d::Identity()}, {bun4, T_bun0_bun4}}, opt);
  ASSERT_TRUE(refined.patches[1].converged);
  const Eigen::Isometry3d& C = refined.patches[1].correction;
  double moved2 = 0;
  for (const geom::Vec3& p : bun4_in_base) moved2 += (C * p - p).squaredNorm();
  const std::vector<geom::Vec3> after(refined.cloud.points.begin() + 397,
                                      refined.cloud.points.end());
  const Overlap o2 = rms_nn(after, bun000.points, 5.0);
  // Measured: 0.59 mm RMS shift, 0.55°, dense RMS 0.81 → 0.86 mm — on 4 mm sampling GICP
  // cannot beat the truth, but must not leave it by more than the sampling allows.
  EXPECT_LT(std::sqrt(moved2 / static_cast<double>(bun4_in_base.size())), 1.0);
  EXPECT_LT(o2.rms_mm, 1.0);
}

}  // namespace
}  // namespace seampath::scan
