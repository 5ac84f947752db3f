// Stripe decoder on simulated images against the simulator's ground truth (issue 4).
#include "seampath/scan/stripe_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "seampath/scan/simulator.hpp"

namespace {

using namespace seampath::scan;
using seampath::geom::TriangleMesh;
using seampath::geom::Vec3;

// The example calibration of scanner_model_test with the pattern narrowed to n ∈ [10, 70], so
// that both of its ends fall on the image at d ≈ 400 (61 stripes).
Calibration calib() { return example_calibration(); }

struct Check {
  int points = 0, misindexed = 0, evaluated = 0, nearer = 0;  // nearer: d < 405 (on the object)
  double mean_err = 0, max_err = 0;
};

// Each decoded point against the truth at its pixel: the light plane there (index) and the true
// depth on its camera ray (error along the ray, which bounds the distance to the surface).
Check check(const DecodedScan& dec, const SimulatedScan& sim, const Calibration& c) {
  Check k;
  k.points = int(dec.points.size());
  for (const auto& p : dec.points) {
    const int r = int(std::lround(p.row));
    const Vec3& gt = sim.point_S[sim.index(r, p.col)];
    if (std::isfinite(gt.x()) && std::lround(project(c, gt).n) != p.stripe) ++k.misindexed;
    const double d_true = true_depth_at(sim, p.row, p.col);
    if (!std::isfinite(d_true)) continue;
    if (d_true < 405) ++k.nearer;
    const Vec3 dir(-1, (p.col - c.h0) * c.P, -(p.row - c.v0) * c.P);
    const double err = std::abs((c.Dp - p.p_S.x()) - d_true) * dir.norm();
    k.mean_err += err, k.max_err = std::max(k.max_err, err), ++k.evaluated;
  }
  if (k.evaluated) k.mean_err /= k.evaluated;
  return k;
}

using seampath::geom::merged;

DecodedScan decode_ok(const SimulatedScan& sim, const Calibration& c) {
  auto dec = decode(GreyImage::from_u8(sim.width, sim.height, sim.image), c);
  EXPECT_TRUE(dec) << (dec ? "" : dec.error().message);
  return dec ? *dec : DecodedScan{};
}

TEST(StripeDecoder, PlaneAtCalibrationDepth) {
  const Calibration c = calib();
  const SimulatedScan sim = simulate(plane_mesh(0, -500, 500, -500, 500), c, {});
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  EXPECT_EQ(k.misindexed, 0);
  EXPECT_EQ(dec.stripes_found, 61);  // the whole pattern, indexed from its two ends
  EXPECT_GT(k.points, 61 * 1200);
  EXPECT_LT(k.mean_err, 0.05);
  double mean_abs_x = 0;
  for (const auto& p : dec.points) mean_abs_x += std::abs(p.p_S.x());
  EXPECT_LT(mean_abs_x / double(dec.points.size()), 0.05);
  const TriangleMesh mesh = grid_mesh(dec, c, 2.0);
  EXPECT_GT(mesh.triangles.size(), std::size_t(2 * 60 * 1200));
}

// With d ∈ [300, 500] a stripe has ~20 candidate indices. Background stripes are indexed by
// stacking up to both ends of the pattern. The box below floats 10 mm in front of the plane and the
// web of the square-on T-joint is cut off from the flange by a depth jump and by the shadow beside
// it, so no stripe connects them to an indexed one: their stripes are ambiguous and must be
// rejected (the printed counts show 0 points on them). What these tests pin: nothing
// mis-indexed, every accepted point within 0.2 mm. TJointSeenAtFortyFiveDegrees is the scan
// pose a weld seam is scanned in, where every stripe crosses the joint and all of it decodes.
// A box tilted about y and z in front of a background plane.
TriangleMesh tilted_box_scene() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.35, Vec3::UnitY()) * Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  return merged(plane_mesh(-40, -500, 500, -500, 500),
               seampath::geom::transformed(box_mesh({-30, -60, -20}, {20, 60, 60}), T));
}

TEST(StripeDecoder, TiltedBoxWithNoise) {
  const Calibration c = calib();
  SimulationOptions o;
  o.noise_sigma = 2, o.seed = 11;
  const SimulatedScan sim = simulate(tilted_box_scene(), c, o);
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  EXPECT_EQ(k.misindexed, 0);
  EXPECT_GT(k.points, 20000);
  EXPECT_LT(k.max_err, 0.2);
  std::printf("tilted box: %d points (%d on the box), %d stripes, %d segments rejected, mean %.4f max %.4f mm\n",
              k.points, k.nearer, dec.stripes_found, dec.segments_rejected, k.mean_err, k.max_err);
}

TEST(StripeDecoder, TiltedBoxBlurredWithNoise) {
  // With optical blur the same scene keeps every point within 0.25 mm (one point of ~75 000 at
  // 0.21 mm when this was written): blur widens the stripes and lowers their peaks.
  const Calibration c = calib();
  SimulationOptions o;
  o.noise_sigma = 2, o.seed = 11, o.blur_sigma_px = 0.7;
  const SimulatedScan sim = simulate(tilted_box_scene(), c, o);
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  EXPECT_EQ(k.misindexed, 0);
  EXPECT_GT(k.points, 20000);
  EXPECT_LT(k.max_err, 0.25);
}

TEST(StripeDecoder, TJointWithNoise) {
  const Calibration c = calib();
  SimulationOptions o;
  o.noise_sigma = 2, o.seed = 12;
  // Flange (front face d = 410) and a web standing 40 mm towards the scanner from it.
  const TriangleMesh scene = merged(box_mesh({-30, -400, -400}, {-10, 400, 400}), box_mesh({-10, -150, 120}, {25, 150, 128}));
  const SimulatedScan sim = simulate(scene, c, o);
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  EXPECT_EQ(k.misindexed, 0);
  EXPECT_GT(k.points, 20000);
  EXPECT_LT(k.max_err, 0.2);
  std::printf("T-joint: %d points (%d on the web), %d stripes, %d segments rejected, mean %.4f max %.4f mm\n",
              k.points, k.nearer, dec.stripes_found, dec.segments_rejected, k.mean_err, k.max_err);
}

TriangleMesh quad_mesh(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TriangleMesh m;
  m.vertices = {a, b, c, d};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  seampath::geom::update_face_normals(m);
  return m;
}

// A T-joint as a weld scanner sees it: turned 45° about the joint line, so that the flange and
// the web both face the scanner and every stripe runs from one plate across the joint onto the
// other (the joint line is vertical on the image). Crease at y = 0, d = 450; the plates rise
// 45° towards the scanner to d = 300 at |y| = 150.
TEST(StripeDecoder, TJointSeenAtFortyFiveDegrees) {
  const Calibration c = calib();
  SimulationOptions o;
  o.noise_sigma = 2, o.seed = 13;
  const TriangleMesh scene = merged(quad_mesh({-50, 0, -600}, {-50, 0, 600}, {100, -150, 600}, {100, -150, -600}),
                                   quad_mesh({-50, 0, -600}, {100, 150, -600}, {100, 150, 600}, {-50, 0, 600}));
  const SimulatedScan sim = simulate(scene, c, o);
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  int flange = 0, web = 0, at_joint = 0;
  for (const auto& p : dec.points) {
    const double y = p.p_S.y();
    flange += y < -5, web += y > 5, at_joint += std::abs(y) < 3;
  }
  std::printf("T-joint at 45°: %d points (flange %d, web %d, within 3 mm of the joint %d), %d stripes, "
              "%d segments rejected, mean %.4f max %.4f mm\n",
              k.points, flange, web, at_joint, dec.stripes_found, dec.segments_rejected, k.mean_err, k.max_err);
  EXPECT_EQ(k.misindexed, 0);
  EXPECT_LT(k.max_err, 0.2);
  EXPECT_GT(flange, 20000);
  EXPECT_GT(web, 20000);
  // The weld seam itself: each of the ~40 stripes crossing the joint leaves points beside it.
  EXPECT_GT(at_joint, 40 * 10);
}

TEST(StripeDecoder, AmbiguousWithoutThePatternEndsIsRejectedNotGuessed) {
  // A small patch sees only some middle stripes: each peak has many candidates (d ∈ [300, 500])
  // and no pattern end to anchor the chain, so nothing may be indexed.
  const Calibration c = calib();
  const SimulatedScan sim = simulate(plane_mesh(0, -100, 100, 40, 80), c, {});
  const DecodedScan dec = decode_ok(sim, c);
  EXPECT_EQ(dec.points.size(), 0u);
  EXPECT_GT(dec.segments_rejected, 0);
}

TEST(StripeDecoder, TwoCandidatesResolvedByConnectivityOrRejected) {
  Calibration c = calib();
  c.depth_range_mm = {395, 415};  // every peak has two (sometimes three) candidate indices
  SimulationOptions o;
  o.noise_sigma = 2;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.03, Vec3::UnitY()));
  o.T_S_mesh = T;
  // A large plane (depth 400–410 mm): stacked stripes up to the pattern's ends fix the indices.
  const SimulatedScan big = simulate(plane_mesh(-5, -600, 600, -600, 600), c, o);
  const DecodedScan dec_big = decode_ok(big, c);
  const Check k_big = check(dec_big, big, c);
  EXPECT_EQ(k_big.misindexed, 0);
  EXPECT_GT(k_big.points, 50000);
  // A small patch shows no pattern end: its peaks stay ambiguous and must be rejected.
  const SimulatedScan small = simulate(plane_mesh(-5, -150, 150, -40, 40), c, o);
  const DecodedScan dec_small = decode_ok(small, c);
  const Check k_small = check(dec_small, small, c);
  EXPECT_EQ(k_small.misindexed, 0);
  std::printf("two candidates: large plane %d points (%d stripes), patch %d points, %d segments rejected\n",
              k_big.points, dec_big.stripes_found, k_small.points, dec_small.segments_rejected);
}

// Stripes drawn straight from the model (DESIGN.md §4): stripe n of a surface at depth d lies
// on the row v0 + Ds/(P·d) − W·n/(P·Dp); FWHM 4 px, 200 grey levels over an ambient of 10.
struct DrawnStripe {
  int n;
  std::function<double(int)> depth_mm;  // of the surface, per column
  int first_col, last_col;
};
GreyImage draw_stripes(const Calibration& c, const std::vector<DrawnStripe>& stripes) {
  std::vector<double> light(std::size_t(c.width) * c.height, 10.0);
  const double sigma = 4.0 / 2.354820045;
  for (const DrawnStripe& s : stripes) {
    for (int col = s.first_col; col <= s.last_col; ++col) {
      const double row = c.v0 + c.Ds / (c.P * s.depth_mm(col)) - c.W * s.n / (c.P * c.Dp);
      for (int r = std::max(0, int(row) - 8); r <= std::min(c.height - 1, int(row) + 8); ++r)
        light[std::size_t(r) * c.width + col] += 200 * std::exp(-(r - row) * (r - row) / (2 * sigma * sigma));
    }
  }
  std::vector<std::uint8_t> px(light.size());
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = std::uint8_t(std::lround(std::min(255.0, light[i])));
  return GreyImage::from_u8(c.width, c.height, px);
}

// The issue trials' scanner: a pitch of 66.7 rows, and a depth range (505–700 mm) narrower than
// one pitch, so every peak has at most one candidate index.
Calibration trial_calibration() {
  Calibration c;
  c.Ds = 50, c.Dp = 600, c.W = 20, c.P = 1.0 / 2000;
  c.v0 = 511.5, c.h0 = 639.5, c.width = 1280, c.height = 1024;
  c.n_min = -8, c.n_max = 14, c.depth_range_mm = {505, 700};
  return c;
}

TEST(StripeDecoder, AChanceLinkAcrossADepthJumpDoesNotRejectTheStripesItTouches) {
  // A near surface (520 mm) shows stripes
  // −1 … 10 on columns 100–1100; below its edge, a far patch (680 mm) shows stripes −3 and −4 on
  // 41 columns. There stripe −3 lies 1.32 pitches below stripe −1, taken for its neighbour with
  // the stacking tolerance at 0.35 (at the default 0.2 the same happens in real views: the
  // sweep's tee from 45/+60, 2026-12-24, lost 80 % of its points so). The link says −3 = −1 − 1,
  // which both stripes' own candidates contradict: the link must go, not the stripes.
  const Calibration c = trial_calibration();
  const auto at = [](double d) { return [d](int) { return d; }; };
  std::vector<DrawnStripe> stripes;
  for (int n = -1; n <= 10; ++n) stripes.push_back({n, at(520), 100, 1100});
  stripes.push_back({-3, at(680), 600, 640});
  stripes.push_back({-4, at(680), 600, 640});
  DecodeOptions opt;
  opt.neighbour_gap_tolerance = 0.35;
  auto dec = decode(draw_stripes(c, stripes), c, opt);
  ASSERT_TRUE(dec) << dec.error().message;
  EXPECT_EQ(dec->links_dropped, 1);
  std::map<int, int> per_stripe;
  for (const auto& p : dec->points) {
    ++per_stripe[p.stripe];
    const double depth = c.Dp - p.p_S.x(), expected = p.stripe >= -1 ? 520 : 680;
    EXPECT_NEAR(depth, expected, 0.05) << "stripe " << p.stripe << " col " << p.col;
  }
  ASSERT_EQ(per_stripe.size(), 14u);  // −4, −3 and −1 … 10: none rejected
  for (int n = -1; n <= 10; ++n) EXPECT_GT(per_stripe[n], 950) << "stripe " << n;
  EXPECT_GT(per_stripe[-3], 25);
  EXPECT_GT(per_stripe[-4], 25);
}

TEST(StripeDecoder, AStripeRunningOutOfTheDepthRangeIsNotDecodedAsItsAlias) {
  // A surface that comes nearer from 600 mm (column 100) to 460 mm (column 1100), 1/d linear in
  // the column: past column 718 it is nearer than the range's 505 mm. Between 505 and 477 mm no
  // index fits a peak; nearer than 477 mm the index one lower puts it inside the range, at
  // 650–700 mm: an alias 200 mm behind the surface, as a view of a long part sees its near end.
  // The stripe runs on through the stretch where nothing fits, so its pieces are one stripe: the
  // far piece, with the fewer points, is rejected. Every point decoded must be where the
  // surface is, and only where it is in range.
  const Calibration c = trial_calibration();
  const auto depth = [](int col) { return 1 / (1 / 600.0 + (1 / 460.0 - 1 / 600.0) * (col - 100) / 1000.0); };
  std::vector<DrawnStripe> stripes;
  for (int n = 0; n <= 6; ++n) stripes.push_back({n, depth, 100, 1100});
  auto dec = decode(draw_stripes(c, stripes), c);
  ASSERT_TRUE(dec) << dec.error().message;
  int in_range_cols = 0;
  for (int col = 100; col <= 1100; ++col) in_range_cols += depth(col) >= 505;
  std::map<int, int> per_stripe;
  for (const auto& p : dec->points) {
    ++per_stripe[p.stripe];
    EXPECT_NEAR(c.Dp - p.p_S.x(), depth(p.col), 0.05) << "stripe " << p.stripe << " col " << p.col;
    EXPECT_GE(depth(p.col), 505 - 0.5) << "stripe " << p.stripe << " col " << p.col;
  }
  EXPECT_GE(dec->links_dropped, 1);
  ASSERT_EQ(per_stripe.size(), 7u);
  for (int n = 0; n <= 6; ++n) EXPECT_GT(per_stripe[n], in_range_cols - 20) << "stripe " << n;
}

TEST(StripeDecoder, DarkImageHasNoStripes) {
  const Calibration c = calib();
  GreyImage img;
  img.width = c.width, img.height = c.height;
  img.data.assign(std::size_t(c.width) * c.height, 12);
  auto dec = decode(img, c);
  ASSERT_FALSE(dec);
  EXPECT_EQ(dec.error().code, DecodeErrorCode::no_stripes);
}

TEST(StripeDecoder, SaturatedImageHasNoStripes) {
  const Calibration c = calib();
  GreyImage img;
  img.width = c.width, img.height = c.height, img.max_level = 255;
  img.data.assign(std::size_t(c.width) * c.height, 255);
  auto dec = decode(img, c);
  ASSERT_FALSE(dec);
  EXPECT_EQ(dec.error().code, DecodeErrorCode::no_stripes);
}

TEST(StripeDecoder, StrongAmbientLightAndWeakStripes) {
  // Ambient 120 grey levels under stripes of only 100 above it, noise σ = 2: the threshold is
  // relative to the local background, so the plane still decodes in full and on depth (centre
  // noise grows as σ/amplitude, so the mean error bound is that of σ = 4 at full amplitude).
  const Calibration c = calib();
  SimulationOptions o;
  o.ambient = 120, o.amplitude = 100, o.noise_sigma = 2, o.seed = 5;
  const SimulatedScan sim = simulate(plane_mesh(0, -500, 500, -500, 500), c, o);
  const DecodedScan dec = decode_ok(sim, c);
  const Check k = check(dec, sim, c);
  EXPECT_EQ(k.misindexed, 0);
  std::set<int> indices;
  for (const auto& p : dec.points) indices.insert(p.stripe);
  EXPECT_EQ(indices.size(), 61u);  // every stripe of the pattern (some in more than one segment)
  EXPECT_GT(k.points, 61 * 1200);
  EXPECT_LT(k.mean_err, 0.05);
}

TEST(StripeDecoder, WrongSizeIsRejected) {
  const Calibration c = calib();
  GreyImage img;
  img.width = 640, img.height = 480;
  img.data.assign(640 * 480, 0);
  auto dec = decode(img, c);
  ASSERT_FALSE(dec);
  EXPECT_EQ(dec.error().code, DecodeErrorCode::size_mismatch);
}

TEST(StripeDecoder, GarbageBytesAreUnreadable) {
  const std::vector<std::uint8_t> bytes = {1, 2, 3, 4, 5, 6, 7, 8};
  auto img = read_image(bytes);
  ASSERT_FALSE(img);
  EXPECT_EQ(img.error().code, DecodeErrorCode::unreadable_image);
}

}  // namespace
