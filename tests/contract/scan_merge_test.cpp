// Contract of POST /v1/scans/merge (issue 4 point 4): patches with known poses land on their
// hand-computed base-frame positions, ICP recovers a known pose error, and bad patches are
// problems that point at the patch.
#include <cmath>
#include <set>
#include <utility>

#include "scan_fixture.hpp"
#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::contract {
namespace {

std::string xyz_text(const std::vector<geom::Vec3>& points, double scale = 1.0) {
  std::string out;
  for (const geom::Vec3& p : points) {
    out += std::to_string(p.x() * scale) + " " + std::to_string(p.y() * scale) + " " + std::to_string(p.z() * scale) + "\n";
  }
  return out;
}

// 10×10 points at (i + 0.5, j + 0.5, −100) mm: a plane 100 mm below its sensor (the frame origin).
std::vector<geom::Vec3> plane_patch() {
  std::vector<geom::Vec3> p;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) p.emplace_back(i + 0.5, j + 0.5, -100.0);
  return p;
}

TEST_F(ScanContract, OverlappingPlanePatchesMergeOntoTheHandComputedVoxelGrid) {
  // Patch a: identity rotation, sensor at z = 100 → base points (i + 0.5, j + 0.5, 0).
  // Patch b, in metres: Rz(90°) maps (x, y, z) → (−y, x, z), then +(15, 0, 100) → base
  // (14.5 − j, i + 0.5, 0). Together: x ∈ {0.5 … 14.5}, y ∈ {0.5 … 9.5}, overlapping where
  // x ∈ {5.5 … 9.5}; every point is a 1 mm voxel centre, so averaging keeps them exactly:
  // 15 × 10 = 150 points, against 200 without downsampling.
  const std::string a = store(xyz_text(plane_patch()), "text/plain");
  const std::string b = store(xyz_text(plane_patch(), 1e-3), "text/plain");
  const double h = std::sqrt(0.5);
  nlohmann::json body = {{"patches", {{{"cloud", a}, {"format", "xyz"}, {"pose", {{"position", {0, 0, 100}}, {"quaternion", {1, 0, 0, 0}}}}},
                                      {{"cloud", b}, {"units", "m"}, {"pose", {{"position", {15, 0, 100}}, {"quaternion", {h, 0, 0, h}}}}}}}};
  auto r = post("/v1/scans/merge", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-merge-response.schema.json"));
  auto out = nlohmann::json::parse(r.body);
  ASSERT_EQ(out["points"], 150);
  for (const auto& p : out["report"]["patches"]) {
    EXPECT_EQ(p["points_read"], 100);
    EXPECT_EQ(p["dropped_non_finite"], 0);
    EXPECT_FALSE(p["refined"]);
    EXPECT_TRUE(geom::decode_transform(p["correction"])->isApprox(Eigen::Isometry3d::Identity()));
  }
  const auto rows = ply_float_rows(read_back(out["cloud"]), 6);
  ASSERT_EQ(rows.size(), 150u);
  std::set<std::pair<int, int>> cells;
  for (const auto& v : rows) {
    const double cx = std::floor(v[0]), cy = std::floor(v[1]);
    EXPECT_NEAR(v[0], cx + 0.5, 1e-4);
    EXPECT_NEAR(v[1], cy + 0.5, 1e-4);
    EXPECT_NEAR(v[2], 0.0, 1e-4);
    EXPECT_NEAR(v[5], 1.0, 1e-4);  // normals face both sensors, above the plane
    EXPECT_TRUE(cx >= 0 && cx <= 14 && cy >= 0 && cy <= 9) << cx << " " << cy;
    cells.emplace(static_cast<int>(cx), static_cast<int>(cy));
  }
  EXPECT_EQ(cells.size(), 150u);  // each cell of the 15 × 10 grid once

  body["voxel_mm"] = 0;
  r = post("/v1/scans/merge", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body)["points"], 200);
}

// A weld-corner surface: the faces x = 0, y = 0, z = 0 of [0, 40]³, sampled on a grid starting
// at `s` with 1 mm steps.
std::vector<geom::Vec3> corner(double s) {
  std::vector<geom::Vec3> p;
  for (double u = s; u < 40; u += 1.0) {
    for (double v = s; v < 40; v += 1.0) {
      p.emplace_back(0, u, v);
      p.emplace_back(u, 0, v);
      p.emplace_back(u, v, 0);
    }
  }
  return p;
}

TEST_F(ScanContract, IcpRemovesATwoMillimetrePoseErrorBetweenTwoViewsOfACorner) {
  // Two views of the corner, sampled differently (grids offset by 0.5 mm), from sensors at
  // different poses. View b's pose is reported 2 mm off along d = (0.6, 0, 0.8):
  // T_given = Tr(2d)·T_true, so the correction must be T_true·T_given⁻¹ = Tr(−2d).
  const Eigen::Isometry3d T_base_a(Eigen::Translation3d(150, 150, 150));
  const Eigen::Isometry3d T_base_b = Eigen::Translation3d(140, 165, 150) *
                                     Eigen::AngleAxisd(0.2, geom::Vec3(1, -1, 0.5).normalized());
  const geom::Vec3 error(1.2, 0, 1.6);  // 2 mm along d
  const Eigen::Isometry3d T_given_b = Eigen::Translation3d(error) * T_base_b;
  std::vector<geom::Vec3> a = corner(0.5), b = corner(1.0);
  for (geom::Vec3& p : a) p = T_base_a.inverse() * p;
  for (geom::Vec3& p : b) p = T_base_b.inverse() * p;
  nlohmann::json body = {{"patches", {{{"cloud", store(xyz_text(a), "text/plain")}, {"pose", geom::encode_pose(T_base_a)}},
                                      {{"cloud", store(xyz_text(b), "text/plain")}, {"pose", geom::encode_pose(T_given_b)}}}},
                         {"voxel_mm", 0}, {"refine_icp", true}, {"icp", {{"max_correspondence_mm", 5}, {"max_iterations", 100}}}};
  auto r = post("/v1/scans/merge", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-merge-response.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  const auto& report = out["report"]["patches"];
  EXPECT_FALSE(report[0]["refined"]);
  ASSERT_TRUE(report[1]["refined"]);
  ASSERT_TRUE(report[1]["converged"]);
  const Eigen::Isometry3d C = *geom::decode_transform(report[1]["correction"]);
  // C must move every point of the patch by −2d: checked at the corner and the faces' far ends.
  for (const geom::Vec3& p : {geom::Vec3(0, 0, 0), geom::Vec3(40, 40, 0), geom::Vec3(0, 40, 40), geom::Vec3(40, 0, 40)}) {
    EXPECT_LT((C * p - p + error).norm(), 0.1) << p.transpose() << " moved by " << (C * p - p).transpose();
  }
  EXPECT_LT(report[1]["fitness_mm2"].get<double>(), 1.0);  // the 0.5 mm grid offset, not the 2 mm error

  // The merged cloud keeps patch order: b's points come after a's, all back on the corner faces.
  const auto rows = ply_float_rows(read_back(out["cloud"]), 6);
  ASSERT_EQ(rows.size(), a.size() + b.size());
  double worst = 0;
  for (std::size_t i = a.size(); i < rows.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::min({std::abs(rows[i][0]), std::abs(rows[i][1]), std::abs(rows[i][2])})));
  }
  EXPECT_LT(worst, 0.1);
}

TEST_F(ScanContract, MergeErrorsPointAtThePatch) {
  const std::string good = store(xyz_text(plane_patch()), "text/plain");
  auto pointer = [](const http::ClientResponse& r) { return nlohmann::json::parse(r.body)["errors"][0]["pointer"]; };

  auto r = post("/v1/scans/merge", R"({"patches": []})");
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches");
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}}, {{"cloud", "sha256:123"}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches/1/cloud");
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}}, {{"cloud", "sha256:" + std::string(64, 'c')}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 404));
  EXPECT_EQ(pointer(r), "/patches/1/cloud");

  const std::string unreadable = store("ply\nformat binary_little_endian 1.0\nelement vertex 5\nend_header\n", "application/x-ply");
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}}, {{"cloud", good}}, {{"cloud", unreadable}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches/2/cloud");
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}}, {{"cloud", store("1 2 3\n4 5 6\n", "text/plain")}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches/1/cloud");  // two points: no normals can be estimated
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}, {"pose", {{"position", {0, 0, 0}}, {"quaternion", {2, 0, 0, 0}}}}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches/0/pose/quaternion");

  start({"--max-merge-patches", "2"});
  r = post("/v1/scans/merge", nlohmann::json{{"patches", {{{"cloud", good}}, {{"cloud", good}}, {{"cloud", good}}}}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(pointer(r), "/patches");
}

}  // namespace
}  // namespace seampath::contract
