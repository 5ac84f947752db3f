// How well the scan places a control point, and what ICP may learn from it (issue 15): the local
// fit's covariance against the spread of its answers over many noisy scans of the same surface
// (Monte Carlo, the independent expectation), the verdict's `uncertain` rule, and ICP pairs with
// incompatible normals (a CAD side face against the top face's points beside its edge), and pairs
// measured on the CAD's planes where the scan's normals are off at the edges.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "seampath/registration/icp.hpp"
#include "seampath/registration/scan_surface.hpp"
#include "seampath/registration/verdict.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// Points every `pitch` mm on the rectangle origin + a·e1 + b·e2 (a in [0, la], b in [0, lb]),
// moved by Gaussian noise σ along the face's normal n, with n as their normal.
void add_face(geom::PointCloud& c, const Vec3& origin, const Vec3& e1, double la, const Vec3& e2, double lb,
              const Vec3& n, double pitch, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, sigma);
  for (double a = 0; a <= la + 1e-9; a += pitch)
    for (double b = 0; b <= lb + 1e-9; b += pitch) {
      c.points.push_back(origin + a * e1 + b * e2 + (sigma > 0 ? g(rng) : 0.0) * n);
      c.normals.push_back(n);
    }
}

// A plane's crossing: the variance the fit reports along the line matches the variance of the
// crossings over 120 noisy scans of the plane (σ 0.2 mm, 0.5 mm pitch), within a factor of 1.6.
TEST(PointUncertainty, PlaneCrossingVarianceMatchesItsSpreadOverNoisyScans) {
  const Vec3 d = Vec3(std::sin(0.35), 0, -std::cos(0.35));  // 20° off the plane's normal, into it
  const Vec3 p = Vec3(0.3, -0.2, 0) - 5 * d;                 // 5 mm before the plane z = 0
  double sum_t = 0, sum_t2 = 0, predicted = 0;
  const int runs = 120;
  for (int k = 0; k < runs; ++k) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(k + 1));
    geom::PointCloud c;
    add_face(c, Vec3(-20, -20, 0), Vec3::UnitX(), 40, Vec3::UnitY(), 40, Vec3::UnitZ(), 0.5, 0.2, rng);
    auto s = ScanSurface::from_cloud(std::move(c));
    ASSERT_TRUE(s);
    const LineHit h = s->intersect_line(p, d, 20);
    ASSERT_TRUE(h.hit) << h.miss;
    EXPECT_FALSE(h.seam);
    sum_t += h.t, sum_t2 += h.t * h.t;
    predicted += d.dot(h.covariance * d);
    // All of it along the line: the point is on the line by construction.
    EXPECT_LT((h.covariance - d.dot(h.covariance * d) * d * d.transpose()).norm(), 1e-12);
  }
  const double mean = sum_t / runs, var = sum_t2 / runs - mean * mean;
  predicted /= runs;
  std::printf("crossing: spread of t %.5f mm², predicted %.5f mm²\n", var, predicted);
  EXPECT_NEAR(mean, 5.0, 4 * std::sqrt(var / runs) + 1e-3);  // unbiased
  EXPECT_GT(var / predicted, 1 / 1.6);
  EXPECT_LT(var / predicted, 1.6);
}

// A seam's point: a floor (z = 0, y ≥ 0) and a wall (y = 0, z ≥ 0), each with σ 0.15 mm across
// it, the approach line at 45° into their corner. The covariance across the corner line matches
// the spread of the seam points over 120 noisy scans, within a factor of 1.6 in its trace.
TEST(PointUncertainty, SeamPointCovarianceMatchesItsSpreadOverNoisyScans) {
  const Vec3 d = Vec3(0, -1, -1).normalized();
  const Vec3 p = Vec3(0.2, 0, 0) - 8 * d;
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero(), predicted = Eigen::Matrix2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> yz;
  const int runs = 120;
  for (int k = 0; k < runs; ++k) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(1000 + k));
    geom::PointCloud c;
    add_face(c, Vec3(-20, 0.25, 0), Vec3::UnitX(), 40, Vec3::UnitY(), 30, Vec3::UnitZ(), 0.5, 0.15, rng);
    add_face(c, Vec3(-20, 0, 0.25), Vec3::UnitX(), 40, Vec3::UnitZ(), 30, Vec3::UnitY(), 0.5, 0.15, rng);
    auto s = ScanSurface::from_cloud(std::move(c));
    ASSERT_TRUE(s);
    const LineHit h = s->intersect_line(p, d, 20);
    ASSERT_TRUE(h.hit) << h.miss;
    ASSERT_TRUE(h.seam);
    yz.emplace_back(h.point.y(), h.point.z());
    mean += yz.back();
    predicted += h.covariance.bottomRightCorner<2, 2>();
    EXPECT_LT(h.covariance.row(0).norm(), 0.05 * h.covariance.trace());  // next to nothing along the corner line (x)
  }
  mean /= runs;
  for (const auto& v : yz) sum += (v - mean) * (v - mean).transpose();
  sum /= runs - 1;
  predicted /= runs;
  std::printf("seam: spread trace %.5f mm², predicted %.5f mm²; mean (%.4f, %.4f)\n", sum.trace(), predicted.trace(),
              mean.x(), mean.y());
  EXPECT_LT(mean.norm(), 4 * std::sqrt(sum.trace() / runs) + 1e-3);  // unbiased: the corner is at y = z = 0
  EXPECT_GT(sum.trace() / predicted.trace(), 1 / 1.6);
  EXPECT_LT(sum.trace() / predicted.trace(), 1.6);
}

// The rule: a measured point beyond max_uncertainty_mm is a reason with its figure and limit;
// a missed point has none; 0 turns the check off.
TEST(PointUncertainty, VerdictFlagsAnUncertainPointAndNamesIt) {
  std::vector<TranslatedControlPoint> pts(3);
  for (auto& p : pts) p.missed = false, p.deviation_mm = 0.01;
  pts[0].uncertainty_mm = 0.05, pts[1].uncertainty_mm = 0.09;
  pts[2].missed = true, pts[2].uncertainty_mm = 0.5, pts[2].miss_reason = "occluded from the camera";
  VerdictOptions o;
  o.max_uncertainty_mm = 0.07;
  const VerdictResult v = decide(0.05, pts, o);
  EXPECT_EQ(v.verdict, Verdict::flagged);
  int uncertain = 0;
  for (const auto& r : v.reasons) {
    if (r.code != ReasonCode::uncertain) continue;
    ++uncertain;
    EXPECT_EQ(r.control_point, std::optional<std::size_t>(1));
    EXPECT_DOUBLE_EQ(r.value, 0.09);
    EXPECT_DOUBLE_EQ(r.limit, 0.07);
    EXPECT_NE(r.message.find("uncertain by 0.090 mm"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("more than 0.070 mm"), std::string::npos) << r.message;  // whole, limit included
  }
  EXPECT_EQ(uncertain, 1);
  o.max_uncertainty_mm = 0;
  for (const auto& r : decide(0.05, pts, o).reasons) EXPECT_NE(r.code, ReasonCode::uncertain);
}

// A plate's top face scanned, its side faces not. The CAD sample has both: a side face's samples
// find the top face's points beside the edge within the gate. Counted as pairs of the final
// pass, they would claim to fix the plate's sideways place, which nothing in the scan does; with
// compatible normals only, both sideways translations are reported weak. On the CAD's tangent
// planes (the default) the side faces' pairs measure sideways, where the two sides cancel, and
// the height stays exact; on the scan's planes their feet lift the plate during the iterations
// (the top face's pairs would move it back), and the height is reported as not settled.
TEST(IcpNormals, UnseenSideFacesDoNotFixThePose) {
  std::mt19937_64 rng(3);
  geom::PointCloud cad;
  add_face(cad, Vec3(-50, -50, 10), Vec3::UnitX(), 100, Vec3::UnitY(), 100, Vec3::UnitZ(), 2, 0, rng);
  add_face(cad, Vec3(50, -50, 0), Vec3::UnitY(), 100, Vec3::UnitZ(), 10, Vec3::UnitX(), 1, 0, rng);
  add_face(cad, Vec3(-50, -50, 0), Vec3::UnitY(), 100, Vec3::UnitZ(), 10, -Vec3::UnitX(), 1, 0, rng);
  add_face(cad, Vec3(-50, 50, 0), Vec3::UnitX(), 100, Vec3::UnitZ(), 10, Vec3::UnitY(), 1, 0, rng);
  add_face(cad, Vec3(-50, -50, 0), Vec3::UnitX(), 100, Vec3::UnitZ(), 10, -Vec3::UnitY(), 1, 0, rng);
  geom::PointCloud scan;
  add_face(scan, Vec3(-50, -50, 10), Vec3::UnitX(), 100, Vec3::UnitY(), 100, Vec3::UnitZ(), 1, 0, rng);
  auto s = ScanSurface::from_cloud(std::move(scan));
  ASSERT_TRUE(s);
  auto weak_axes = [](const IcpResult& r) {
    int x = 0, y = 0, z = 0;
    for (const auto& w : r.conditioning.weak) {
      if (!w.translation) continue;
      x += std::abs(w.axis.x()) > 0.9, y += std::abs(w.axis.y()) > 0.9, z += std::abs(w.axis.z()) > 0.9;
    }
    return std::array<int, 3>{x, y, z};
  };
  IcpOptions o;
  o.sample_points = 0;
  auto on_cad = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(on_cad);
  EXPECT_NEAR(on_cad->T_scan_cad.translation().z(), 0, 0.01);
  EXPECT_EQ(weak_axes(*on_cad), (std::array<int, 3>{1, 1, 0}));
  o.plane = PairPlane::scan;
  auto r = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(r);
  // The iterations count the side faces' pairs, whose feet on the top face's tangent plane lift
  // the plate: it ends 3.1 mm high (half the side faces' 10 mm, weighed against the top face).
  // The top face's own pairs would move it back down: the height has not settled, and says so.
  EXPECT_NEAR(r->T_scan_cad.translation().z(), 3.1, 0.2);
  EXPECT_EQ(weak_axes(*r), (std::array<int, 3>{1, 1, 1}));
  const auto unsettled = std::find_if(r->conditioning.weak.begin(), r->conditioning.weak.end(),
                                      [](const WeakDirection& w) { return w.translation && std::abs(w.axis.z()) > 0.9; });
  ASSERT_NE(unsettled, r->conditioning.weak.end());
  EXPECT_NEAR(unsettled->unsettled_mm, r->T_scan_cad.translation().z(), 0.05);
  EXPECT_NE(unsettled->description.find("has not settled"), std::string::npos) << unsettled->description;
  o.max_normal_angle_deg = 180;  // every pair counted: the side faces' false claim shows
  auto all = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(all);
  EXPECT_EQ(weak_axes(*all), (std::array<int, 3>{0, 0, 1}));
}

}  // namespace
}  // namespace seampath::registration

namespace seampath::registration {
namespace {

// ICP on the CAD's tangent planes (PairPlane::cad): three faces of a block's corner, scanned
// with a known pose, each scan point's normal exact except within 3 mm of an edge, where it is
// tilted 35° towards the neighbouring face (as a stripe scan's grid normals are where the next
// stripe lies on the other face). The pairs measured on the CAD's exact planes recover the pose;
// measured on the scan's normals, the edges' pairs pull it off.
TEST(IcpPlanes, ScanNormalsOffAtTheEdgesDoNotPullThePose) {
  std::mt19937_64 rng(7);
  geom::PointCloud cad;
  add_face(cad, Vec3(0, 0, 40), Vec3::UnitX(), 60, Vec3::UnitY(), 60, Vec3::UnitZ(), 1.5, 0, rng);   // top
  add_face(cad, Vec3(0, 0, 0), Vec3::UnitY(), 60, Vec3::UnitZ(), 40, -Vec3::UnitX(), 1.5, 0, rng);  // x = 0
  add_face(cad, Vec3(0, 0, 0), Vec3::UnitX(), 60, Vec3::UnitZ(), 40, -Vec3::UnitY(), 1.5, 0, rng);  // y = 0
  geom::PointCloud part;
  add_face(part, Vec3(0, 0, 40), Vec3::UnitX(), 60, Vec3::UnitY(), 60, Vec3::UnitZ(), 0.7, 0.01, rng);
  add_face(part, Vec3(0, 0, 0), Vec3::UnitY(), 60, Vec3::UnitZ(), 40, -Vec3::UnitX(), 0.7, 0.01, rng);
  add_face(part, Vec3(0, 0, 0), Vec3::UnitX(), 60, Vec3::UnitZ(), 40, -Vec3::UnitY(), 0.7, 0.01, rng);
  // Near an edge of the block (x = 0, y = 0 or z = 40), the normal leans 35° towards the other face.
  for (std::size_t i = 0; i < part.points.size(); ++i) {
    const Vec3& p = part.points[i];
    Vec3& n = part.normals[i];
    const Vec3 towards = std::abs(p.x()) < 3 && n.x() == 0 ? Vec3(-1, 0, 0)
                         : std::abs(p.y()) < 3 && n.y() == 0 ? Vec3(0, -1, 0)
                         : std::abs(p.z() - 40) < 3 && n.z() == 0 ? Vec3(0, 0, 1)
                                                                  : Vec3::Zero();
    if (!towards.isZero()) n = (std::cos(35 * std::numbers::pi / 180) * n + std::sin(35 * std::numbers::pi / 180) * towards).normalized();
  }
  const Eigen::Isometry3d truth = Eigen::Translation3d(0.8, -0.6, 0.5) * Eigen::AngleAxisd(0.01, Vec3(1, 2, 3).normalized());
  auto s = ScanSurface::from_cloud(geom::transformed(std::move(part), truth));
  ASSERT_TRUE(s);
  IcpOptions o;
  o.max_iterations = 100;
  auto on_cad = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
  o.plane = PairPlane::scan;
  auto on_scan = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(on_cad);
  ASSERT_TRUE(on_scan);
  const auto [cad_deg, cad_mm] = pose_difference(on_cad->T_scan_cad, truth);
  const auto [scan_deg, scan_mm] = pose_difference(on_scan->T_scan_cad, truth);
  std::printf("on the CAD's planes %.4f° %.4f mm (%d iterations); on the scan's normals %.4f° %.4f mm (%d)\n", cad_deg, cad_mm,
              on_cad->iterations, scan_deg, scan_mm, on_scan->iterations);
  EXPECT_LT(cad_deg, 0.005);
  EXPECT_LT(cad_mm, 0.01);
  EXPECT_GT(scan_mm + 10 * scan_deg, 3 * (cad_mm + 10 * cad_deg));  // the scan's normals are what cost it
}

}  // namespace
}  // namespace seampath::registration
