// ICP against known transforms on a synthetic plate part (issue 5 unit tests): each method
// recovers T; without the visibility constraint the error is worse; conditioning warnings.
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "seampath/registration/coarse.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// The scanner looks down and along +x, +y: it sees the base top, the web's −y side, the
// gusset's −x side and the plate tops (three orthogonal plane families).
const Vec3 kView(0.35, 0.45, -1);

struct Scene {
  geom::TriangleMesh mesh = test::plate_part();
  Eigen::Isometry3d T_true = test::make_pose(Vec3(1, 2, 3), 4.0, Vec3(12, -8, 13));
  geom::PointCloud cad = test::visible_sample(mesh, kView, 20000, 1);
  // Partial overlap: the scan misses the part's end x > 80 and the base's far edge y > 60.
  geom::PointCloud scan_points = test::make_scan(test::visible_sample(mesh, kView, 60000, 2), T_true, 0.05, 3,
                                                 [](const Vec3& p) { return p.x() < 80 && p.y() < 60; });
};

const Scene& scene() {
  static const Scene s;
  return s;
}

IcpOptions options_for(IcpMethod m) {
  IcpOptions o;
  o.method = m;
  o.max_correspondence_mm = 30;  // the initial offset is ~20 mm
  o.max_iterations = 100;
  if (m == IcpMethod::point_to_point) {
    // Plain point-to-point converges linearly along directions that few pairs fix (here x, by the
    // gusset alone); a robust kernel slows that further, and this scene has no outliers.
    o.kernel = RobustKernel::none;
    o.max_iterations = 400;
  }
  return o;
}

const char* name(IcpMethod m) {
  return m == IcpMethod::point_to_point ? "point_to_point" : m == IcpMethod::point_to_plane ? "point_to_plane" : "symmetric";
}

class MethodTest : public ::testing::TestWithParam<IcpMethod> {};

TEST_P(MethodTest, RecoversKnownTransformOnPartialOneSidedScan) {
  const Scene& s = scene();
  const auto surface = ScanSurface::from_cloud(s.scan_points);
  ASSERT_TRUE(surface) << surface.error().message;
  const auto r = register_icp(s.cad, *surface, Eigen::Isometry3d::Identity(), options_for(GetParam()));
  ASSERT_TRUE(r) << r.error().message;
  const auto [deg, mm] = pose_difference(r->T_scan_cad, s.T_true);
  std::printf("[%s] visible CAD (%zu pts) vs scan (%zu pts): error %.4f deg %.4f mm, %d iterations (%s), "
              "fitness %.3f, rmse %.4f mm, %.1f ms (corr %.1f, solve %.1f)\n",
              name(GetParam()), s.cad.points.size(), s.scan_points.points.size(), deg, mm, r->iterations,
              to_string(r->stop), r->fitness, r->rmse_mm, r->timing.total_ms, r->timing.correspondences_ms,
              r->timing.solve_ms);
  EXPECT_TRUE(r->converged) << r->stop_message;
  EXPECT_LT(deg, 0.05);
  EXPECT_LT(mm, 0.05);
  EXPECT_TRUE(r->conditioning.weak.empty()) << r->warnings.front();
  EXPECT_GT(r->fitness, 0.8);  // the scan misses ~15% of the visible CAD
  EXPECT_LT(r->rmse_mm, 0.1);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, MethodTest,
                         ::testing::Values(IcpMethod::point_to_point, IcpMethod::point_to_plane, IcpMethod::symmetric));

// The paper's §5 point: the whole CAD (back faces included) against a one-sided scan is biased.
TEST(IcpVisibility, WholeCadAgainstOneSidedScanIsWorse) {
  const Scene& s = scene();
  const auto surface = ScanSurface::from_cloud(s.scan_points);
  ASSERT_TRUE(surface);
  const geom::PointCloud whole = test::whole_sample(s.mesh, 40000, 4);
  const IcpOptions o = options_for(IcpMethod::point_to_plane);
  const auto vis = register_icp(s.cad, *surface, Eigen::Isometry3d::Identity(), o);
  const auto all = register_icp(whole, *surface, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(vis && all);
  const auto [vdeg, vmm] = pose_difference(vis->T_scan_cad, s.T_true);
  const auto [adeg, amm] = pose_difference(all->T_scan_cad, s.T_true);
  std::printf("visibility-constrained: %.4f deg %.4f mm; whole CAD: %.4f deg %.4f mm (%.0fx / %.0fx worse)\n", vdeg,
              vmm, adeg, amm, adeg / vdeg, amm / vmm);
  EXPECT_GT(amm, 10 * vmm);
  EXPECT_GT(amm, 0.2);
}

TEST(IcpConditioning, StraightSeamOnFlatPlatesWarnsAboutSlidingAlongIt) {
  const geom::TriangleMesh mesh = test::plate_part(/*gusset=*/false);
  const Vec3 view(0, 0.45, -1);
  const geom::PointCloud cad = test::visible_sample(mesh, view, 10000, 1);
  const auto surface = ScanSurface::from_cloud(test::make_scan(test::visible_sample(mesh, view, 30000, 2),
                                                               Eigen::Isometry3d::Identity(), 0.05, 3));
  ASSERT_TRUE(surface);
  const auto r = register_icp(cad, *surface);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->conditioning.weak.size(), 1u);
  const WeakDirection& w = r->conditioning.weak[0];
  std::printf("seam: %s; eigenvalue ratio %.3g; warning: %s\n", w.description.c_str(), r->conditioning.ratio,
              r->warnings.front().c_str());
  EXPECT_TRUE(w.translation);
  EXPECT_GT(std::abs(w.axis.x()), 0.99);
  EXPECT_NE(r->warnings.front().find("translation along"), std::string::npos);
}

// With freeze_weak_directions the part keeps its initial (nominal) position along the seam and
// every constrained direction is still recovered; without it, along-seam motion is not the data's.
TEST(IcpConditioning, FreezingKeepsTheNominalAlongTheSeam) {
  const geom::TriangleMesh mesh = test::plate_part(/*gusset=*/false);
  const Vec3 view(0, 0.45, -1);
  const geom::PointCloud cad = test::visible_sample(mesh, view, 10000, 1);
  // True pose: 3 mm along the seam (x, unobservable), 2 mm in y, −1 mm in z, 1.5° about x.
  const Eigen::Isometry3d T_true = test::make_pose(Vec3::UnitX(), 1.5, Vec3(3, 2, -1));
  const auto surface = ScanSurface::from_cloud(test::make_scan(test::visible_sample(mesh, view, 30000, 2), T_true, 0.05, 3));
  ASSERT_TRUE(surface);
  IcpOptions o;
  o.freeze_weak_directions = true;
  const auto r = register_icp(cad, *surface, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(r) << r.error().message;
  const Vec3 t = r->T_scan_cad.translation();
  const double deg = Eigen::AngleAxisd(T_true.linear().transpose() * r->T_scan_cad.linear()).angle() * 180 / std::numbers::pi;
  std::printf("frozen seam: t = [%.4f %.4f %.4f] (truth [3 2 -1], x not observable), rotation error %.4f deg, %d it (%s)\n",
              t.x(), t.y(), t.z(), deg, r->iterations, to_string(r->stop));
  EXPECT_TRUE(r->converged);
  EXPECT_NEAR(t.x(), 0, 0.05);  // kept at the nominal
  EXPECT_NEAR(t.y(), 2, 0.05);
  EXPECT_NEAR(t.z(), -1, 0.05);
  EXPECT_LT(deg, 0.05);
  ASSERT_EQ(r->conditioning.weak.size(), 1u);  // and still reported
}

TEST(IcpConditioning, BoxCornerIsFullyConstrained) {
  const Scene& s = scene();
  const auto surface = ScanSurface::from_cloud(s.scan_points);
  ASSERT_TRUE(surface);
  const auto r = register_icp(s.cad, *surface, s.T_true, options_for(IcpMethod::point_to_plane));
  ASSERT_TRUE(r);
  std::printf("corner: eigenvalue ratio %.3g (threshold 0.05), eigenvalues", r->conditioning.ratio);
  for (int k = 0; k < 6; ++k) std::printf(" %.3g", r->conditioning.eigenvalues(k));
  std::printf("\n");
  EXPECT_TRUE(r->conditioning.weak.empty());
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_GT(r->conditioning.ratio, 0.05);
}

TEST(Residuals, GlobalRmseOfTheTruePoseIsTheNoise) {
  const Scene& s = scene();
  const auto surface = ScanSurface::from_cloud(s.scan_points);
  ASSERT_TRUE(surface);
  const auto r = surface_residuals(s.cad.points, s.T_true, *surface, {.gate_mm = 2});
  ASSERT_TRUE(r);
  std::printf("residuals at truth: rmse %.4f mean %.4f median %.4f p95 %.4f max %.4f mm, coverage %.3f (%zu excluded)\n",
              r->stats.rmse_mm, r->stats.mean_mm, r->stats.median_mm, r->stats.p95_mm, r->stats.max_mm, r->coverage,
              r->excluded);
  // Local planes average ~10 noisy points: the residual is about σ = 0.05 mm, not more.
  EXPECT_LT(r->stats.rmse_mm, 0.08);
  EXPECT_GT(r->coverage, 0.8);
  EXPECT_LT(r->coverage, 0.95);  // the cropped ends are excluded, not counted
  EXPECT_GT(r->excluded, 1000u);
}

// A scanned mesh instead of a cloud: exact closest points on its triangles (Embree point query).
// A scanned mesh is one-sided (what the scanner saw): the part's triangles that face the view.
// (Against the closed CAD mesh, a web point 20 mm off locks onto the web's far face.)
TEST(IcpMesh, RecoversKnownTransformAgainstAScannedMesh) {
  const Scene& s = scene();
  geom::TriangleMesh front = s.mesh;
  front.triangles.clear();
  for (std::size_t t = 0; t < s.mesh.triangles.size(); ++t)
    if (s.mesh.face_normals[t].dot(kView) < 0) front.triangles.push_back(s.mesh.triangles[t]);
  geom::update_face_normals(front);
  const auto surface = ScanSurface::from_mesh(geom::transformed(front, s.T_true));
  ASSERT_TRUE(surface);
  EXPECT_TRUE(surface->has_mesh());
  for (const IcpMethod m : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    const auto r = register_icp(s.cad, *surface, Eigen::Isometry3d::Identity(), options_for(m));
    ASSERT_TRUE(r) << r.error().message;
    const auto [deg, mm] = pose_difference(r->T_scan_cad, s.T_true);
    std::printf("[%s, mesh] error %.5f deg %.5f mm, %d iterations (%s), rmse %.5f mm, %.1f ms\n", name(m), deg, mm,
                r->iterations, to_string(r->stop), r->rmse_mm, r->timing.total_ms);
    EXPECT_LT(deg, 0.01);
    EXPECT_LT(mm, 0.01);
    const auto g = surface_residuals(s.cad.points, r->T_scan_cad, *surface, {.gate_mm = 1});
    ASSERT_TRUE(g);
    EXPECT_LT(g->stats.max_mm, 0.02);  // noise-free CAD points on a noise-free mesh
    EXPECT_EQ(g->excluded, 0u);
  }
}

// A part placed far from nominal (35° and 120 mm off): plain ICP from nominal fails, coarse
// alignment (FPFH + sample consensus) then ICP recovers the pose.
TEST(CoarseAlignment, FarFromNominalThenIcp) {
  const Scene& s = scene();
  const Eigen::Isometry3d T_far = test::make_pose(Vec3(0.2, -0.3, 1), 35, Vec3(120, -60, 30));
  const auto surface = ScanSurface::from_cloud(test::make_scan(test::visible_sample(s.mesh, kView, 60000, 2), T_far, 0.05, 3));
  ASSERT_TRUE(surface);
  const IcpOptions o = options_for(IcpMethod::point_to_plane);
  const auto plain = register_icp(s.cad, *surface, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(plain);
  const auto coarse = coarse_align(s.cad, *surface);
  ASSERT_TRUE(coarse) << coarse.error().message;
  const auto fine = register_icp(s.cad, *surface, coarse->T_scan_cad, o);
  ASSERT_TRUE(fine);
  const auto [pdeg, pmm] = pose_difference(plain->T_scan_cad, T_far);
  const auto [cdeg, cmm] = pose_difference(coarse->T_scan_cad, T_far);
  const auto [fdeg, fmm] = pose_difference(fine->T_scan_cad, T_far);
  std::printf("far placement: ICP alone %.2f deg %.1f mm (%s); coarse %.2f deg %.2f mm in %.0f ms (%s); then ICP "
              "%.4f deg %.4f mm, %d iterations\n",
              pdeg, pmm, to_string(plain->stop), cdeg, cmm, coarse->ms, coarse->message.c_str(), fdeg, fmm,
              fine->iterations);
  EXPECT_TRUE(coarse->found);
  EXPECT_GT(pmm, 10);
  EXPECT_LT(fdeg, 0.05);
  EXPECT_LT(fmm, 0.05);
}

}  // namespace
}  // namespace seampath::registration
