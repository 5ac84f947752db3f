// The demo cell of the sample job, checked with the core libraries alone: the picks hit the
// nominal seam, and a simulated stripe scan of the real part decodes onto the real part, with
// points on both plates beside every control point (so the job has something to register).
#include "seampath/workpiece/demo_cell.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/scan/simulator.hpp"
#include "seampath/scan/stripe_decoder.hpp"

namespace {

using namespace seampath;

TEST(DemoCell, PicksHitTheNominalSeam) {
  const workpiece::DemoCell cell = workpiece::tjoint_demo_cell(false);
  const geom::TriangleMesh cad = geom::transformed(workpiece::tjoint_mesh({}), cell.T_base_nominal);
  const raycast::RayScene scene(cad);
  ASSERT_EQ(cell.picks.size(), 3u);
  for (std::size_t i = 0; i < cell.picks.size(); ++i) {
    const auto hit = scene.intersect({cell.picks[i].origin, cell.picks[i].direction});
    ASSERT_TRUE(hit.hit);
    const geom::Vec3 p = cell.picks[i].origin + hit.t * cell.picks[i].direction;
    const geom::Vec3 seam = cell.T_base_nominal * workpiece::tjoint_seam_point({}, 40.0 + 60.0 * double(i));
    EXPECT_LT((p - seam).norm(), 1e-6) << "pick " << i;
    EXPECT_NEAR(hit.t, 80, 1e-6);
  }
}

void expect_scan_on_part(bool deformed) {
  const workpiece::DemoCell cell = workpiece::tjoint_demo_cell(deformed);
  const Eigen::Isometry3d T_base_S = cell.robot_pose * cell.hand_eye;
  scan::SimulationOptions o;
  o.noise_sigma = 2, o.seed = 3;
  o.T_S_mesh = T_base_S.inverse() * cell.T_base_true;
  const geom::TriangleMesh part = workpiece::tjoint_mesh(cell.part);
  const scan::SimulatedScan sim = scan::simulate(part, cell.calibration, o);
  auto dec = scan::decode(scan::GreyImage::from_u8(sim.width, sim.height, sim.image), cell.calibration);
  ASSERT_TRUE(dec) << dec.error().message;
  const std::vector<geom::Vec3> base = scan::to_base(*dec, T_base_S);
  // Each point against the simulator's truth on its camera ray (as the decoder's tests do), and
  // how many lie beside each real seam point.
  const scan::Calibration& c = cell.calibration;
  const Eigen::Isometry3d T_part_base = cell.T_base_true.inverse();
  double worst = 0;
  int evaluated = 0;
  std::array<int, 3> near_seam{};
  for (std::size_t k = 0; k < base.size(); ++k) {
    const auto& q = dec->points[k];
    const double d_true = scan::true_depth_at(sim, q.row, q.col);
    if (std::isfinite(d_true)) {
      const geom::Vec3 dir(-1, (q.col - c.h0) * c.P, -(q.row - c.v0) * c.P);
      worst = std::max(worst, std::abs((c.Dp - q.p_S.x()) - d_true) * dir.norm());
      ++evaluated;
    }
    const geom::Vec3 p = T_part_base * base[k];
    for (int i = 0; i < 3; ++i) near_seam[i] += (p - workpiece::tjoint_seam_point(cell.part, 40.0 + 60 * i)).norm() < 10;
  }
  std::printf("demo cell%s: %zu points (%d checked), %d segments, worst error %.3f mm, within 10 mm of the seam points %d %d %d\n",
              deformed ? " (deformed)" : "", base.size(), evaluated, dec->stripes_found, worst, near_seam[0], near_seam[1], near_seam[2]);
  // 41 stripes of the narrowed pattern across ~470 columns of part.
  EXPECT_GT(base.size(), 15000u);
  EXPECT_GT(evaluated, 15000);
  EXPECT_LT(worst, 0.25);
  for (int n : near_seam) EXPECT_GT(n, 100);
}

TEST(DemoCell, ScanOfTheRealPartDecodesOntoIt) { expect_scan_on_part(false); }
TEST(DemoCell, ScanOfTheDeformedPartDecodesOntoIt) { expect_scan_on_part(true); }

}  // namespace
