// ICP on the dense scene of surfel_scene.hpp, on surfels and on the raw points, from the default
// subsample of the sample and from the whole sample.
#include <cstdio>

#include <gtest/gtest.h>

#include "seampath/registration/icp.hpp"
#include "surfel_scene.hpp"

namespace seampath::registration {
namespace {

using namespace test;  // the dense scene (surfel_scene.hpp) and the parts (synthetic_parts.hpp)

// ---------------------------------------------------------------------------------------------
// 3. ICP on its default subsample of the sample recovers T on the dense scan, as ICP on the
// whole sample does, on surfels and on the raw points.

IcpOptions icp_options(IcpMethod m) {
  IcpOptions o;
  o.method = m;
  o.max_correspondence_mm = 30;  // the initial offset is ~20 mm
  o.max_iterations = 100;
  return o;
}

TEST(SurfelIcp, RecoversKnownTransformOnTheDenseScanFromASubsample) {
  const DenseScene& s = scene();
  ASSERT_GT(s.surfels.surfel_count(), 0u);
  ASSERT_EQ(s.points.surfel_count(), 0u);
  const IcpOptions defaults;
  ASSERT_GT(s.cad.points.size(), 2 * defaults.sample_points);  // the subsample is in use
  for (const IcpMethod method : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    const char* name = method == IcpMethod::point_to_plane ? "point_to_plane" : "symmetric";
    IcpOptions all = icp_options(method);
    all.sample_points = 0;
    const auto sub = register_icp(s.cad, s.surfels, Eigen::Isometry3d::Identity(), icp_options(method));
    const auto whole = register_icp(s.cad, s.surfels, Eigen::Isometry3d::Identity(), all);
    const auto raw = register_icp(s.cad, s.points, Eigen::Isometry3d::Identity(), icp_options(method));
    ASSERT_TRUE(sub) << sub.error().message;
    ASSERT_TRUE(whole) << whole.error().message;
    ASSERT_TRUE(raw) << raw.error().message;
    const auto [sdeg, smm] = pose_difference(sub->T_scan_cad, s.T_true);
    const auto [wdeg, wmm] = pose_difference(whole->T_scan_cad, s.T_true);
    const auto [rdeg, rmm] = pose_difference(raw->T_scan_cad, s.T_true);
    const auto [ddeg, dmm] = pose_difference(sub->T_scan_cad, whole->T_scan_cad);
    std::printf("[%s] surfels, %zu-point subsample: %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] surfels, whole sample (%zu):  %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] points (no surfels), %zu:     %.5f deg %.5f mm, %d it (%s), rmse %.4f, %.1f ms\n"
                "[%s] subsample vs whole: %.5f deg %.5f mm\n",
                name, sub->sample_points, sdeg, smm, sub->iterations, to_string(sub->stop), sub->rmse_mm,
                sub->timing.total_ms, name, whole->sample_points, wdeg, wmm, whole->iterations, to_string(whole->stop),
                whole->rmse_mm, whole->timing.total_ms, name, raw->sample_points, rdeg, rmm, raw->iterations,
                to_string(raw->stop), raw->rmse_mm, raw->timing.total_ms, name, ddeg, dmm);
    // every k-th point of the sample: at most sample_points, more than half of it
    EXPECT_LE(sub->sample_points, defaults.sample_points) << name;
    EXPECT_GT(sub->sample_points, defaults.sample_points / 2) << name;
    EXPECT_EQ(whole->sample_points, s.cad.points.size()) << name;
    EXPECT_LE(sub->correspondences, sub->sample_points) << name;
    for (const auto* r : {&*sub, &*whole, &*raw}) {
      EXPECT_TRUE(r->converged) << name << ": " << r->stop_message;
      EXPECT_GT(r->fitness, 0.9) << name;
    }
    EXPECT_LT(sdeg, 0.05) << name;
    EXPECT_LT(smm, 0.05) << name;
    EXPECT_LT(wdeg, 0.05) << name;
    EXPECT_LT(wmm, 0.05) << name;
    EXPECT_LT(rdeg, 0.05) << name;
    EXPECT_LT(rmm, 0.05) << name;
    EXPECT_LT(ddeg, 0.01) << name;
    EXPECT_LT(dmm, 0.01) << name;
  }
}

}  // namespace
}  // namespace seampath::registration
