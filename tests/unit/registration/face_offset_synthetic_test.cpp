// The verdict's face check on a small face: a 20 × 15 mm block on the plate part, welded 1 mm
// off its place, is seen by ~100 of the CAD sample's points, too few to count against the whole
// sample (fewer than 1 in 50 of the matched points) but with the scan's points on it in close
// agreement. Its offset is then measured well (0.05 mm noise, standard error ~0.005 mm) and
// names the part; a small face whose points scatter more than the tolerance is not judged.
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "seampath/registration/verify.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

geom::TriangleMesh part_with_block(double block_shift_y) {
  geom::TriangleMesh m = test::plate_part();
  test::add_box(m, Vec3(-60, -50 - block_shift_y, 0), Vec3(-40, -35 - block_shift_y, 15));
  geom::update_face_normals(m);
  return m;
}

std::vector<VerdictReason> face_reasons(const geom::TriangleMesh& real_part, double noise_mm, std::size_t* used = nullptr) {
  const Vec3 view(0.35, 0.45, -1);
  const Eigen::Isometry3d T_true = test::make_pose(Vec3(1, -2, 1), 1.5, Vec3(4, -3, 2));
  const geom::PointCloud cad = test::visible_sample(part_with_block(0), view, 20000, 1);
  const auto surface =
      ScanSurface::from_cloud(test::make_scan(test::visible_sample(real_part, view, 60000, 2), T_true, noise_mm, 3));
  EXPECT_TRUE(surface);
  if (!surface) return {};
  VerifyOptions o;
  o.icp.max_correspondence_mm = 15;
  o.verdict.local_rmse_mm = 5;  // the face check alone
  const std::vector<path::ControlPointFrames> none;
  const auto v = verify(cad, *surface, none, T_true * test::make_pose(Vec3(0, 0, 1), 0.5, Vec3(1, 1, 0)), o);
  EXPECT_TRUE(v) << (v ? "" : v.error().message);
  if (!v) return {};
  if (used) *used = v->residuals.used;
  std::vector<VerdictReason> out;
  for (const VerdictReason& r : v->verdict.reasons)
    if (r.code == ReasonCode::face_offset) out.push_back(r), std::printf("  %s\n", r.message.c_str());
  return out;
}

std::size_t samples_in(const std::string& message) {
  const auto open = message.find(" samples)");
  const auto start = message.rfind('(', open);
  return open == std::string::npos ? 0 : std::stoul(message.substr(start + 1, open - start - 1));
}

TEST(FaceOffset, ASmallFaceOneMillimetreOffIsNamed) {
  std::size_t used = 0;
  const auto reasons = face_reasons(part_with_block(1), 0.05, &used);
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_NEAR(reasons[0].value, 1.0, 0.05);  // the block's −y face, by hand: the shift
  EXPECT_DOUBLE_EQ(reasons[0].limit, 0.3);
  // The real face stands 1 mm out along its normal: the CAD's lies inside the scan.
  EXPECT_NE(reasons[0].message.find("inside the scan"), std::string::npos) << reasons[0].message;
  const std::size_t samples = samples_in(reasons[0].message);
  EXPECT_GE(samples, 50u);
  EXPECT_LT(samples, used / 50) << "a face this small was judged before only by its share of the sample";
}

TEST(FaceOffset, TheSoundPartIsNotJudgedOffAtLowOrHighNoise) {
  // At 0.5 mm of noise the small faces' medians wander by ~0.06 mm (1.25·σ/√100), and their
  // points scatter past the 0.3 mm tolerance: they are not judged, and the large faces are fitted.
  for (const double noise : {0.05, 0.5}) EXPECT_TRUE(face_reasons(part_with_block(0), noise).empty()) << noise;
}

}  // namespace
}  // namespace seampath::registration
