// The calibration's optional `detection` settings reach the decoder and the mesher: each one,
// pushed to an extreme on the same simulated plane image, changes the outcome the way it must.
#include "scan_fixture.hpp"

namespace seampath::contract {
namespace {

TEST_F(ScanContract, CalibrationDetectionSettingsReachDecoderAndMesher) {
  const std::string image = store(simulated_plane_png(2), "image/png");
  auto decode = [&](const nlohmann::json& detection) {
    nlohmann::json c = calibration();
    if (!detection.is_null()) c["detection"] = detection;
    return post("/v1/scans/decode", nlohmann::json{{"image", image}, {"calibration", c}, {"robot_pose", kIdentity},
                                                   {"hand_eye", kIdentity}}.dump());
  };
  auto r = decode(nullptr);
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto plain = nlohmann::json::parse(r.body);

  // min_contrast above any 8-bit peak: nothing is detected.
  r = decode({{"min_contrast", 1000}});
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_NE(r.body.find("No stripes detected"), std::string::npos) << r.body;

  // max_depth_jump_mm below the depth noise (σ = 2 grey levels jitters centres by ~0.01 px,
  // ~0.01 mm in depth): the same points, but most triangles are now "depth jumps".
  r = decode({{"max_depth_jump_mm", 1e-4}});
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-result.schema.json"));
  const auto cut = nlohmann::json::parse(r.body);
  EXPECT_EQ(cut["points"], plain["points"]);
  EXPECT_LT(cut["report"]["mesh_triangles"].get<int>(), plain["report"]["mesh_triangles"].get<int>() / 2);

  // max_row_jump_px below the centre jitter: a segment's first link (before it has a slope to
  // extrapolate) mostly fails, so short fragments appear and are rejected, and points are lost.
  r = decode({{"max_row_jump_px", 1e-3}});
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto split = nlohmann::json::parse(r.body);
  EXPECT_GT(split["report"]["segments_rejected"].get<int>(), plain["report"]["segments_rejected"].get<int>() + 100);
  EXPECT_LT(split["points"].get<int>(), plain["points"].get<int>());
}

}  // namespace
}  // namespace seampath::contract
