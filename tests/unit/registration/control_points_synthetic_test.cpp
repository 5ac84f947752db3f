// Control points moved along u onto the scan (with and without a scanned mesh), the verdict on
// a sound and on a deformed part (one plate tilted 2° about its edge), and the verdict's rules.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "seampath/registration/control_points.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/registration/verdict.hpp"
#include "seampath/registration/verify.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

std::vector<path::ControlPointFrames> frames(const std::vector<std::pair<Vec3, Vec3>>& weld_and_u, double standoff) {
  std::vector<path::ControlPointInput> in;
  for (const auto& [p2, u] : weld_and_u) in.push_back({p2 - standoff * u.normalized(), p2});
  auto path = path::build_path(in, {});
  EXPECT_TRUE(path) << path.error().message;
  return path ? *path : std::vector<path::ControlPointFrames>{};
}

// A 60 × 60 mm grid (1 mm pitch) of the plane through `origin` with rotation `R` (normal R·z).
geom::TriangleMesh plane_grid(const Vec3& origin, const Eigen::Matrix3d& R) {
  geom::TriangleMesh m;
  const int n = 61;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.vertices.push_back(origin + R * Vec3(i - 30.0, j - 30.0, 0));
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      m.triangles.emplace_back(a, a + 1, a + n + 1);
      m.triangles.emplace_back(a, a + n + 1, a + n);
    }
  geom::update_face_normals(m);
  return m;
}

class OffsetPlane : public ::testing::TestWithParam<bool> {};

// The scan is a plane crossing the line through T·p2 along T·u exactly 1.5 mm beyond T·p2;
// the line meets it at 30° off its normal, so a point-to-plane distance would say 1.3 mm.
TEST_P(OffsetPlane, DeviationIsTheOffsetAlongU) {
  const bool with_mesh = GetParam();
  const Vec3 p2(3.3, -2.2, 10), u = Vec3(std::sin(std::numbers::pi / 6), 0, -std::cos(std::numbers::pi / 6));
  const auto cps = frames({{p2, u}}, 40);
  const Eigen::Isometry3d T = test::make_pose(Vec3(0.2, 1, 0.1), 3, Vec3(4, -6, 2));
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.1, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  const geom::TriangleMesh plane = geom::transformed(plane_grid(p2 + 1.5 * u, tilt * Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitY()).toRotationMatrix() * tilt.transpose()), T);
  geom::PointCloud cloud;
  cloud.points = plane.vertices;
  const auto surface = with_mesh ? ScanSurface::from_mesh(plane) : ScanSurface::from_cloud(cloud);
  ASSERT_TRUE(surface);
  const auto moved = translate_control_points(cps, T, *surface);
  ASSERT_TRUE(moved) << moved.error().message;
  ASSERT_EQ(moved->size(), 1u);
  const TranslatedControlPoint& c = (*moved)[0];
  std::printf("%s: deviation %.5f mm (offset %.5f)\n", with_mesh ? "mesh" : "cloud", c.deviation_mm, c.offset_mm);
  ASSERT_FALSE(c.missed);
  EXPECT_NEAR(c.deviation_mm, 1.5, 0.01);
  EXPECT_NEAR(c.offset_mm, 1.5, 0.01);
  EXPECT_LT((c.registered - T * p2).norm(), 1e-9);
  EXPECT_LT((c.translated - (T * (p2 + 1.5 * u))).norm(), 0.01);
  EXPECT_NEAR((c.approach - c.translated).norm(), 40, 0.01);  // the approach point moves with it
  EXPECT_LT(c.orientation.angularDistance(Eigen::Quaterniond(T.linear() * cps[0].frame.rotation)), 1e-9);
  // Searching less than the offset finds nothing: the point is reported missed, not guessed.
  const auto short_search = translate_control_points(cps, T, *surface, {.search_mm = 1.0});
  ASSERT_TRUE(short_search);
  EXPECT_TRUE((*short_search)[0].missed);
  const VerdictResult v = decide(0.1, *short_search);
  ASSERT_EQ(v.verdict, Verdict::flagged);
  EXPECT_EQ(v.reasons[0].code, ReasonCode::missed);
  EXPECT_EQ(v.reasons[0].control_point, 0u);
}

INSTANTIATE_TEST_SUITE_P(MeshAndCloud, OffsetPlane, ::testing::Values(true, false));

// The same crossing on a dense scan (361k points with normals, so the surface holds surfels of
// them): the line's crossing is found through the surfels' planes, noise-free to 0.001 mm and
// at σ = 0.05 mm along the normal to 0.01 mm.
TEST(OffsetPlaneDense, DeviationIsTheOffsetAlongUThroughSurfels) {
  const Vec3 p2(3.3, -2.2, 10), u = Vec3(std::sin(std::numbers::pi / 6), 0, -std::cos(std::numbers::pi / 6));
  const auto cps = frames({{p2, u}}, 40);
  const Eigen::Isometry3d T = test::make_pose(Vec3(0.2, 1, 0.1), 3, Vec3(4, -6, 2));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitY()).toRotationMatrix();
  const Vec3 origin = p2 + 1.5 * u;
  for (const double sigma : {0.0, 0.05}) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0, 1);
    geom::PointCloud cloud;
    for (int j = 0; j <= 600; ++j)
      for (int i = 0; i <= 600; ++i) {
        const Vec3 n = T.linear() * R * Vec3::UnitZ();
        cloud.points.push_back(T * (origin + R * Vec3(0.1 * i - 30, 0.1 * j - 30, 0)) + sigma * noise(rng) * n);
        cloud.normals.push_back(n);
      }
    const auto surface = ScanSurface::from_cloud(cloud);
    ASSERT_TRUE(surface);
    ASSERT_GT(surface->surfel_count(), 0u);
    const auto moved = translate_control_points(cps, T, *surface);
    ASSERT_TRUE(moved) << moved.error().message;
    const TranslatedControlPoint& c = (*moved)[0];
    std::printf("dense cloud σ = %.2f (%zu surfels of %.2f mm): deviation %.5f mm\n", sigma, surface->surfel_count(),
                surface->surfel_mm(), c.deviation_mm);
    ASSERT_FALSE(c.missed);
    EXPECT_NEAR(c.deviation_mm, 1.5, sigma > 0 ? 0.01 : 0.001);
    EXPECT_LT((c.translated - T * origin).norm(), sigma > 0 ? 0.01 : 0.001);
  }
}

// A butt joint's plates scanned with a 2 mm gap (y from −0.5 to 1.5) where the CAD has 1 mm
// (−0.5 to 0.5): stripes across the seam (x = −40 … 40 every 20 mm, a point every 0.25 mm along
// y), both plates' tops at z = 0, the seam along x. Control points 0.25 mm from the first plate's
// edge are on its points; where the CAD puts them 0.25 mm short of the second plate's CAD edge,
// which the real plate does not reach, they lie in the gap, by hand 0.75 mm past the first
// plate's last points (and 1.25 mm short of the second's): missed, not placed on the plane the
// two tops span.
TEST(ControlPoints, ACrossingInAGapOfTheScanIsMissed) {
  geom::PointCloud cloud;
  for (double x = -40; x <= 40; x += 20)
    for (double y = -30; y <= 30 + 1e-9; y += 0.25) {
      if (y > -0.5 + 1e-9 && y < 1.5 - 1e-9) continue;
      cloud.points.emplace_back(x, y, 0), cloud.normals.emplace_back(0, 0, 1);
    }
  const auto surface = ScanSurface::from_cloud(cloud);
  ASSERT_TRUE(surface);
  for (const double y : {-0.75, 0.25}) {
    const auto cps = frames({{Vec3(-10, y, 0), Vec3(0, 0, -1)}, {Vec3(10, y, 0), Vec3(0, 0, -1)}}, 30);
    const auto moved = translate_control_points(cps, Eigen::Isometry3d::Identity(), *surface);
    ASSERT_TRUE(moved) << moved.error().message;
    for (const TranslatedControlPoint& c : *moved) {
      SCOPED_TRACE(y);
      if (y < 0) {
        ASSERT_FALSE(c.missed) << c.miss_reason;
        EXPECT_LT((c.translated - c.registered).norm(), 0.01);
      } else {
        ASSERT_TRUE(c.missed);
        EXPECT_NE(c.miss_reason.find("0.75 mm past its points across the seam"), std::string::npos) << c.miss_reason;
      }
    }
  }
}

// A face scanned in rows along the seam (a LiDAR's lines, 2 mm apart at y = −30, −28, …, 30):
// a control point between two rows lies 1 mm from the nearest across the seam, as every point
// between rows does; that interval does not stand out, and the point is measured on the plane.
TEST(ControlPoints, ACrossingBetweenRowsAlongTheSeamIsMeasured) {
  geom::PointCloud cloud;
  for (double y = -30; y <= 30 + 1e-9; y += 2)
    for (double x = -60; x <= 60 + 1e-9; x += 0.5) cloud.points.emplace_back(x, y, 0), cloud.normals.emplace_back(0, 0, 1);
  const auto surface = ScanSurface::from_cloud(cloud);
  ASSERT_TRUE(surface);
  const auto cps = frames({{Vec3(-10, 1, 0), Vec3(0, 0, -1)}, {Vec3(10, 1, 0), Vec3(0, 0, -1)}}, 30);
  const auto moved = translate_control_points(cps, Eigen::Isometry3d::Identity(), *surface);
  ASSERT_TRUE(moved) << moved.error().message;
  for (const TranslatedControlPoint& c : *moved) {
    ASSERT_FALSE(c.missed) << c.miss_reason;
    EXPECT_LT((c.translated - c.registered).norm(), 0.01);
  }
}

// Tilt the web plate (box 2: vertices 8–15) by `deg` about its bottom edge on the −y side.
geom::TriangleMesh tilted_web(double deg) {
  geom::TriangleMesh m = test::plate_part();
  const Eigen::Vector3d pivot(0, -5, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * std::numbers::pi / 180, Vec3::UnitX()).toRotationMatrix();
  for (std::size_t v = 8; v < 16; ++v) m.vertices[v] = pivot + R * (m.vertices[v] - pivot);
  geom::update_face_normals(m);
  return m;
}

struct Outcome {
  VerdictResult verdict;
  std::vector<TranslatedControlPoint> points;
};

Outcome verify(const geom::TriangleMesh& real_part) {
  const Vec3 view(0.35, 0.45, -1);
  const geom::TriangleMesh cad_mesh = test::plate_part();
  const Eigen::Isometry3d T_true = test::make_pose(Vec3(-1, 2, 1), 2, Vec3(5, 3, -4));
  const geom::PointCloud cad = test::visible_sample(cad_mesh, view, 20000, 1);
  const auto surface = ScanSurface::from_cloud(test::make_scan(test::visible_sample(real_part, view, 60000, 2), T_true, 0.05, 3));
  EXPECT_TRUE(surface);
  IcpOptions o;
  o.max_correspondence_mm = 15;
  const auto r = register_icp(cad, *surface, Eigen::Isometry3d::Identity(), o);
  EXPECT_TRUE(r && r->converged);
  const auto g = surface_residuals(cad.points, r->T_scan_cad, *surface, {.gate_mm = 5});
  EXPECT_TRUE(g);
  // Three weld points on the web's −y face 60 mm up (approached along +y), two on the base top.
  const auto cps = frames({{Vec3(-60, -5, 60), Vec3(0, 1, 0)},
                           {Vec3(0, -5, 60), Vec3(0, 1, 0)},
                           {Vec3(40, -5, 60), Vec3(0, 1, 0)},
                           {Vec3(-50, -40, 0), Vec3(0, 0, -1)},
                           {Vec3(30, -40, 0), Vec3(0, 0, -1)}},
                          30);
  const auto moved = translate_control_points(cps, r->T_scan_cad, *surface);
  EXPECT_TRUE(moved);
  Outcome out{decide(g->stats.rmse_mm, *moved), *moved};
  const auto [deg, mm] = pose_difference(r->T_scan_cad, T_true);
  std::printf("ICP %d it, pose error %.3f deg %.3f mm; global rmse %.3f mm; local rmse %.3f mm; deviations:",
              r->iterations, deg, mm, g->stats.rmse_mm, out.verdict.local_rmse_mm);
  for (const auto& p : out.points) std::printf(" %.3f", p.deviation_mm);
  std::printf("; verdict %s\n", to_string(out.verdict.verdict));
  for (const auto& reason : out.verdict.reasons) std::printf("  reason %s: %s\n", to_string(reason.code), reason.message.c_str());
  return out;
}

TEST(Verdict, SoundPartProceeds) {
  const Outcome o = verify(test::plate_part());
  EXPECT_EQ(o.verdict.verdict, Verdict::proceed);
  EXPECT_TRUE(o.verdict.reasons.empty());
  for (const auto& p : o.points) EXPECT_LT(p.deviation_mm, 0.05);
}

TEST(Verdict, PlateTilted2DegreesIsFlaggedAtItsControlPoints) {
  const Outcome o = verify(tilted_web(2));
  EXPECT_EQ(o.verdict.verdict, Verdict::flagged);
  EXPECT_GT(o.verdict.local_rmse_mm, 0.5);
  bool local = false;
  for (const auto& r : o.verdict.reasons) local |= r.code == ReasonCode::local_rmse;
  EXPECT_TRUE(local);
  // The web's points moved by about 60 mm · tan 2° ≈ 2.1 mm less what ICP absorbed; the base's barely.
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(o.points[k].deviation_mm, 0.7) << k;
  for (std::size_t k = 3; k < 5; ++k) EXPECT_LT(o.points[k].deviation_mm, 0.5) << k;
}

TEST(Verdict, CorrectionCapAndThresholdsNameTheirCulprits) {
  std::vector<TranslatedControlPoint> pts(3);
  for (auto& p : pts) p.missed = false, p.deviation_mm = 0.1;
  pts[1].deviation_mm = 6;
  const VerdictResult v = decide(0.7, pts, {.global_rmse_mm = 0.5, .local_rmse_mm = 5, .max_correction_mm = 5});
  EXPECT_EQ(v.verdict, Verdict::flagged);
  ASSERT_EQ(v.reasons.size(), 2u);
  EXPECT_EQ(v.reasons[0].code, ReasonCode::global_rmse);
  EXPECT_DOUBLE_EQ(v.reasons[0].value, 0.7);
  EXPECT_EQ(v.reasons[1].code, ReasonCode::correction_cap);
  EXPECT_EQ(v.reasons[1].control_point, 1u);
  EXPECT_NEAR(v.local_rmse_mm, std::sqrt((0.01 + 36 + 0.01) / 3), 1e-12);
  pts[1].deviation_mm = 0.2;
  EXPECT_EQ(decide(0.3, pts).verdict, Verdict::proceed);
  EXPECT_EQ(decide(0.3, {}).reasons[0].code, ReasonCode::no_control_points);
}

TEST(Verify, OneCallMatchesTheStepsAndFlagsNoOverlap) {
  const Vec3 view(0.35, 0.45, -1);
  const geom::TriangleMesh mesh = test::plate_part();
  const geom::PointCloud cad = test::visible_sample(mesh, view, 5000, 1);
  const auto surface = ScanSurface::from_cloud(test::make_scan(test::visible_sample(mesh, view, 20000, 2),
                                                               Eigen::Isometry3d::Identity(), 0.05, 3));
  ASSERT_TRUE(surface);
  const auto cps = frames({{Vec3(0, -5, 60), Vec3(0, 1, 0)}, {Vec3(30, -40, 0), Vec3(0, 0, -1)}}, 30);
  const auto v = verify(cad, *surface, cps);
  ASSERT_TRUE(v) << v.error().message;
  std::printf("verify: %d iterations, global rmse %.3f mm, local %.3f mm, %s, %.1f ms\n", v->icp.iterations,
              v->verdict.global_rmse_mm, v->verdict.local_rmse_mm, to_string(v->verdict.verdict), v->total_ms);
  EXPECT_EQ(v->verdict.verdict, Verdict::proceed);
  EXPECT_EQ(v->control_points.size(), 2u);
  EXPECT_DOUBLE_EQ(v->verdict.global_rmse_mm, v->residuals.stats.rmse_mm);
  const auto far = verify(cad, *surface, cps, test::make_pose(Vec3::UnitZ(), 0, Vec3(0, 0, 500)));
  ASSERT_TRUE(far);
  EXPECT_EQ(far->icp.stop, StopReason::no_overlap);
  EXPECT_EQ(far->verdict.verdict, Verdict::flagged);
  EXPECT_EQ(far->verdict.reasons[0].code, ReasonCode::not_registered);
}

}  // namespace
}  // namespace seampath::registration
