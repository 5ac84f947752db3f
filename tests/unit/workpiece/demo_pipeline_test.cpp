// The sample job's method on the core libraries alone, without services (issues 3–5 chained):
// CAD at its nominal pose → picks and tool frames → visible surface from the scanner → simulated
// stripe scan of the real part → decode → verify. The nominal run must find every seam point
// within 0.3 mm of where it really is and proceed; the skewed web must be flagged.
#include <gtest/gtest.h>

#include <cmath>

#include "seampath/cad/picking.hpp"
#include "seampath/cad/point_visibility.hpp"
#include "seampath/path/tool_frames.hpp"
#include "seampath/cad/visible_surface.hpp"
#include "seampath/registration/verify.hpp"
#include "seampath/scan/simulator.hpp"
#include "seampath/scan/stripe_decoder.hpp"
#include "seampath/workpiece/demo_cell.hpp"

namespace {

using namespace seampath;

struct Outcome {
  registration::VerifyResult result;
  std::vector<geom::Vec3> truth;
  std::vector<cad::PointState> seen;  // each control point from the scanner (camera and projector)
};

Outcome run_demo(bool deformed) {
  const workpiece::DemoCell cell = workpiece::tjoint_demo_cell(deformed);
  const geom::TriangleMesh cad = geom::transformed(workpiece::tjoint_mesh({}), cell.T_base_nominal);
  const raycast::RayScene cad_scene(cad);

  std::vector<raycast::Ray> rays;
  for (const auto& r : cell.picks) rays.push_back({r.origin, r.direction});
  std::vector<path::ControlPointInput> inputs;
  for (const cad::Pick& p : cad::pick(cad_scene, cad, rays)) {
    EXPECT_TRUE(p.hit);
    inputs.push_back({p.p1, p.p2});
  }
  auto frames = path::build_path(inputs, {});
  EXPECT_TRUE(frames);

  // The CAD as the scanner's camera sees it (S: camera at (Dp, 0, Ds) looking along −x, image
  // right = +y, image down = −z) within its depth range (d = Dp − x is the camera's z), the
  // projector as the second centre: as the job's visible step asks for it.
  const scan::Calibration& c = cell.calibration;
  const Eigen::Isometry3d T_base_S = cell.robot_pose * cell.hand_eye;
  Eigen::Matrix3d R_S_cam;
  R_S_cam.col(0) = geom::Vec3(0, 1, 0), R_S_cam.col(1) = geom::Vec3(0, 0, -1), R_S_cam.col(2) = geom::Vec3(-1, 0, 0);
  Eigen::Isometry3d T_S_cam = Eigen::Isometry3d::Identity();
  T_S_cam.linear() = R_S_cam, T_S_cam.translation() = geom::Vec3(c.Dp, 0, c.Ds);
  cad::PerspectiveView view;
  view.pose = geom::Pose::from_isometry(T_base_S * T_S_cam);
  view.fx = view.fy = 1 / c.P, view.cx = c.h0, view.cy = c.v0, view.width = c.width, view.height = c.height;
  view.near_mm = c.depth_range_mm[0], view.far_mm = c.depth_range_mm[1];
  cad::VisibilityOptions vis;
  vis.view = view;
  vis.second_centre = T_base_S * geom::Vec3(c.Dp, 0, 0);
  vis.max_points = 20000;
  auto visible = cad::sample_visible_surface(cad_scene, cad, vis);
  EXPECT_TRUE(visible) << (visible ? "" : visible.error().message);
  std::vector<cad::ControlPointSight> sights;
  for (const auto& in : inputs) sights.push_back({in.p2, in.p1});
  auto seen = cad::point_visibility(cad_scene, vis, sights);
  EXPECT_TRUE(seen);

  scan::SimulationOptions o;
  o.noise_sigma = 2, o.seed = 5;
  o.T_S_mesh = T_base_S.inverse() * cell.T_base_true;
  const scan::SimulatedScan sim = scan::simulate(workpiece::tjoint_mesh(cell.part), c, o);
  auto dec = scan::decode(scan::GreyImage::from_u8(sim.width, sim.height, sim.image), c);
  EXPECT_TRUE(dec);
  auto surface = registration::ScanSurface::from_mesh(geom::transformed(scan::grid_mesh(*dec, c), T_base_S));
  EXPECT_TRUE(surface) << (surface ? "" : surface.error().message);

  registration::VerifyOptions vo;
  vo.icp.max_correspondence_mm = 10;
  vo.verdict.global_rmse_mm = 0.3, vo.verdict.local_rmse_mm = 0.3;
  auto result = registration::verify(visible->samples, *surface, *frames, Eigen::Isometry3d::Identity(), vo);
  EXPECT_TRUE(result) << (result ? "" : result.error().message);
  return {*result, cell.true_seam_points, seen ? *seen : std::vector<cad::PointState>{}};
}

TEST(DemoPipeline, NominalPartProceedsWithEverySeamPointFound) {
  const Outcome out = run_demo(false);
  const auto& r = out.result;
  std::printf("demo: verdict %s, global RMSE %.3f mm, local RMSE %.3f mm, ICP %d iterations (%s)\n",
              registration::to_string(r.verdict.verdict), r.verdict.global_rmse_mm, r.verdict.local_rmse_mm,
              r.icp.iterations, registration::to_string(r.icp.stop));
  for (const auto& w : r.icp.warnings) std::printf("  ICP warning: %s\n", w.c_str());
  std::printf("  conditioning ratio %.4f\n", r.icp.conditioning.ratio);
  ASSERT_EQ(r.control_points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& cp = r.control_points[i];
    const double err = (cp.translated - out.truth[i]).norm();
    std::printf("  control point %zu: deviation %.3f mm, %.3f mm from the true seam point\n", i, cp.deviation_mm, err);
    EXPECT_FALSE(cp.missed);
    EXPECT_LT(err, 0.3);
  }
  // The scan measured every control point, so the scanner sees each of them.
  EXPECT_EQ(out.seen, std::vector<cad::PointState>(3, cad::PointState::visible));
  EXPECT_EQ(r.verdict.verdict, registration::Verdict::proceed);
}

TEST(DemoPipeline, SkewedWebIsFlagged) {
  const Outcome out = run_demo(true);
  const auto& r = out.result;
  std::printf("demo (skewed web): verdict %s, global RMSE %.3f mm, local RMSE %.3f mm, %zu reasons\n",
              registration::to_string(r.verdict.verdict), r.verdict.global_rmse_mm, r.verdict.local_rmse_mm,
              r.verdict.reasons.size());
  for (const auto& reason : r.verdict.reasons) std::printf("  %s\n", reason.message.c_str());
  EXPECT_EQ(r.verdict.verdict, registration::Verdict::flagged);
  EXPECT_FALSE(r.verdict.reasons.empty());
}

}  // namespace
