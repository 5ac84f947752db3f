// Contract of POST /v1/verify (issue 5 points 2–5): a sound part proceeds with its control points
// where T puts them, a shelf 1.5 mm off moves its control point 1.5 mm and flags the part naming
// it, no overlap is a flagged result, and bad control points are problems that name them.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "registration_fixture.hpp"
#include "seampath/path/tool_frames.hpp"

namespace seampath::contract {
namespace {

// Two picks from above: one on the base, one on the shelf (weld points p2, approach points p1).
std::vector<path::ControlPointFrames> frames() {
  const std::vector<path::ControlPointInput> picks = {{{60, 50, 100}, {60, 50, 0}}, {{160, 80, 140}, {160, 80, 40}}};
  return *path::build_path(picks, {});
}

// A control point as the cad service's /path route writes it (cad-path-response.schema.json).
nlohmann::json path_element(std::size_t index, const path::ControlPointInput& pick, const path::ControlPointFrames& f) {
  auto tool_pose = [&](const geom::Vec3& position) {
    nlohmann::json matrix = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) matrix.push_back({f.frame.rotation(r, 0), f.frame.rotation(r, 1), f.frame.rotation(r, 2)});
    const double deg = 180 / std::numbers::pi;
    return nlohmann::json{{"position", geom::encode_point(position)}, {"quaternion", geom::encode_quaternion(f.frame.quaternion)},
                          {"matrix", matrix},
                          {"angles_deg", {{"theta", f.frame.angles.theta * deg}, {"phi", f.frame.angles.phi * deg}, {"beta", f.frame.angles.beta * deg}}}};
  };
  return {{"index", index}, {"p1", geom::encode_point(pick.p1)}, {"p2", geom::encode_point(pick.p2)},
          {"u", geom::encode_point(f.u)}, {"q", geom::encode_point(f.q)}, {"approach", tool_pose(f.approach)},
          {"weld", tool_pose(f.weld)}, {"retreat", tool_pose(f.retreat)}};
}

// The first control point in cad's form, the second in the minimal form.
nlohmann::json control_points() {
  const auto f = frames();
  nlohmann::json path = {{"approach_mode", "bbox"}, {"control_points", {path_element(0, {{60, 50, 100}, {60, 50, 0}}, f[0])}}};
  EXPECT_TRUE(matches_schema(path.dump(), "cad-path-response.schema.json"));
  return {path["control_points"][0],
          {{"p2", geom::encode_point(f[1].weld)}, {"u", geom::encode_point(f[1].u)}, {"approach", geom::encode_point(f[1].approach)},
           {"retreat", geom::encode_point(f[1].retreat)}, {"orientation", geom::encode_quaternion(f[1].frame.quaternion)}}};
}

void expect_point(const nlohmann::json& j, const geom::Vec3& p, double tol) {
  ASSERT_TRUE(j.is_array() && j.size() == 3) << j;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j[k].get<double>(), p[k], tol) << j;
}

class Verify : public RegistrationContract {
 protected:
  void SetUp() override {
    RegistrationContract::SetUp();
    cad_ = store(cloud::encode_ply(sample(plates(), 2.0, 1.0)));
  }
  nlohmann::json request(const std::vector<Plate>& scanned, const Eigen::Isometry3d& T) {
    return {{"cad_sample", cad_},
            {"scan", {{"cloud", store(cloud::encode_ply(geom::transformed(sample(scanned, 1.5, 0.4), T)))}}},
            {"control_points", control_points()}};
  }
  nlohmann::json verify(const nlohmann::json& body) {
    auto r = post("/v1/verify", body.dump());
    EXPECT_EQ(r.status, 200u) << r.body;
    EXPECT_TRUE(matches_schema(r.body, "registration-verify-response.schema.json"));
    return nlohmann::json::parse(r.body);
  }
  std::string cad_;
};

TEST_F(Verify, ASoundPartProceedsWithItsControlPointsWhereTPutsThem) {
  nlohmann::json body = request(plates(), known_T());
  body["want_residuals"] = true;
  const auto out = verify(body);
  EXPECT_EQ(out["verdict"], "proceed") << out["reasons"];
  EXPECT_TRUE(out["reasons"].empty());
  const auto [deg, mm] = pose_error(*geom::decode_transform(out["transform"]), known_T());
  EXPECT_LT(deg, 0.05);
  EXPECT_LT(mm, 0.05);
  // Exact data, yet not 0: the sample points within ~1 mm of a concave edge between plates (3 %
  // here) read up to 0.46 mm, because a scan point's local plane passes through the centroid of
  // its neighbours, which the other plate pulls off the surface. Bounded here, reported upstream.
  EXPECT_LT(out["global_rmse_mm"].get<double>(), 0.1);
  EXPECT_LT(out["residuals"]["median_mm"].get<double>(), 0.005);
  EXPECT_LT(out["residuals"]["p95_mm"].get<double>(), 0.05);
  EXPECT_LT(out["local_rmse_mm"].get<double>(), 0.05);
  EXPECT_EQ(out["residuals"]["excluded"], 0);
  EXPECT_EQ(out["residuals"]["coverage"], 1.0);
  EXPECT_EQ(out["residuals"]["gate_mm"], 10.0);  // defaults to the ICP gate

  const auto f = frames();
  ASSERT_EQ(out["control_points"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& cp = out["control_points"][k];
    SCOPED_TRACE(cp.dump());
    EXPECT_FALSE(cp["missed"]);
    EXPECT_LT(cp["deviation_mm"].get<double>(), 0.05);
    expect_point(cp["cad"], f[k].weld, 1e-9);
    expect_point(cp["registered"], known_T() * f[k].weld, 0.05);
    expect_point(cp["translated"], known_T() * f[k].weld, 0.05);
    expect_point(cp["approach"], known_T() * f[k].approach, 0.05);
    expect_point(cp["u"], known_T().linear() * f[k].u.normalized(), 1e-3);
    const Eigen::Quaterniond expected(known_T().linear() * f[k].frame.rotation);
    EXPECT_NEAR(std::abs(geom::decode_quaternion(cp["orientation"])->dot(expected)), 1.0, 1e-6);
  }

  // The residual artifact: the registered sample with a float residual_mm after x y z nx ny nz.
  const std::string ply = read_back(out["residuals_artifact"]);
  EXPECT_NE(ply.find("property float nz\nproperty float residual_mm\nend_header\n"), std::string::npos);
  const auto rows = ply_rows(ply, 7);
  ASSERT_EQ(rows.size(), sample(plates(), 2.0, 1.0).points.size());
  std::size_t above = 0;
  for (const auto& row : rows) above += row[6] >= 0.05f;
  EXPECT_LT(above, rows.size() / 20);  // the edge points above, nothing else
}

TEST_F(Verify, AShelfOffByOneAndAHalfMillimetresMovesItsControlPointAndFlagsThePart) {
  // The shelf scanned 1.5 mm above its CAD position. Starting at T with a Tukey kernel of 0.5 mm,
  // ICP holds to the three sound plates (the shelf's pairs get weight 0), so the offset shows at
  // the shelf's control point instead of being spread over the pose.
  nlohmann::json body = request(plates(41.5), known_T());
  body["initial_transform"] = geom::encode_transform(known_T());
  body["options"] = {{"kernel", "tukey"}, {"kernel_scale_mm", 0.5}};
  body["thresholds"] = {{"local_rmse_mm", 0.5}, {"max_correction_mm", 1.0}};
  const auto out = verify(body);
  EXPECT_EQ(out["verdict"], "flagged");
  const auto& cps = out["control_points"];
  EXPECT_LT(cps[0]["deviation_mm"].get<double>(), 0.05);
  EXPECT_NEAR(cps[1]["deviation_mm"].get<double>(), 1.5, 0.05);
  EXPECT_NEAR(cps[1]["offset_mm"].get<double>(), -1.5, 0.05);  // up, against u (which points down)
  EXPECT_NEAR(out["local_rmse_mm"].get<double>(), 1.5 / std::sqrt(2.0), 0.05);

  bool local = false, cap = false;
  for (const auto& reason : out["reasons"]) {
    if (reason["kind"] == "local_rmse") {
      local = true;
      EXPECT_EQ(reason["threshold"], "local_rmse_mm");
      EXPECT_EQ(reason["limit"], 0.5);
      EXPECT_EQ(reason["control_points"], nlohmann::json::array({1}));  // the ones above the threshold
    }
    if (reason["kind"] == "correction_cap") {
      cap = true;
      EXPECT_EQ(reason["control_point"], 1);
      EXPECT_NEAR(reason["value"].get<double>(), 1.5, 0.05);
    }
  }
  EXPECT_TRUE(local) << out["reasons"];
  EXPECT_TRUE(cap) << out["reasons"];
}

TEST_F(Verify, OnAScannedMeshTheControlPointsHitItsTriangles) {
  nlohmann::json body = request(plates(), known_T());
  body["scan"] = {{"mesh", store(cloud::encode_ply(geom::transformed(triangulate(plates(41.5), 40), known_T())))}};
  body["initial_transform"] = geom::encode_transform(known_T());
  body["options"] = {{"kernel", "tukey"}, {"kernel_scale_mm", 0.5}};
  const auto out = verify(body);
  EXPECT_TRUE(out["inputs"]["scan_mesh"]);
  EXPECT_EQ(out["verdict"], "flagged");
  EXPECT_LT(out["control_points"][0]["deviation_mm"].get<double>(), 0.01);
  EXPECT_NEAR(out["control_points"][1]["deviation_mm"].get<double>(), 1.5, 0.01);  // a ray on a plane: exact
  expect_point(out["control_points"][1]["surface_normal"], known_T().linear() * geom::Vec3(0, 0, 1), 1e-3);
}

TEST_F(Verify, NoOverlapIsAFlaggedResultWithoutAGlobalRmse) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1000, 0, 0);
  const auto out = verify(request(plates(), far));
  EXPECT_EQ(out["verdict"], "flagged");
  EXPECT_TRUE(out["global_rmse_mm"].is_null());
  EXPECT_EQ(out["icp"]["stop_reason"], "no_overlap");
  EXPECT_EQ(out["reasons"][0]["kind"], "not_registered");
}

TEST_F(Verify, BadControlPointsAre422sNamingThem) {
  nlohmann::json body = request(plates(), known_T());
  body["control_points"][1]["orientation"] = {1, 1, 0, 0};
  auto r = post("/v1/verify", body.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/control_points/1/orientation");

  body = request(plates(), known_T());
  body["control_points"][1]["u"] = {0, 0, 0};
  r = post("/v1/verify", body.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/control_points/1/u");

  body = request(plates(), known_T());
  body["control_points"][0].erase("weld");  // neither form
  EXPECT_TRUE(is_problem(post("/v1/verify", body.dump()), 422));

  start({"--max-control-points", "1"});
  cad_ = store(cloud::encode_ply(sample(plates(), 2.0, 1.0)));
  r = post("/v1/verify", request(plates(), known_T()).dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/control_points");
}

// Issue 15: the visible step's state of each control point. One the scanner cannot see is missed
// with the reason, whatever scan lies near its line (here the shelf's points are all there).
TEST_F(Verify, AControlPointTheScannerCannotSeeIsMissedWithItsReason) {
  nlohmann::json body = request(plates(), known_T());
  body["control_point_visibility"] = {"visible", "shadowed"};
  const auto out = verify(body);
  EXPECT_EQ(out["verdict"], "flagged");
  const auto& cps = out["control_points"];
  EXPECT_FALSE(cps[0]["missed"].get<bool>());
  EXPECT_TRUE(cps[1]["missed"].get<bool>());
  EXPECT_EQ(cps[1]["miss_reason"], "shadowed from the projector");
  EXPECT_EQ(cps[1]["deviation_mm"], 0.0);
  EXPECT_EQ(cps[1]["translated"], cps[1]["registered"]);
  ASSERT_EQ(out["reasons"].size(), 1u) << out["reasons"];
  EXPECT_EQ(out["reasons"][0]["kind"], "missed");
  EXPECT_EQ(out["reasons"][0]["control_point"], 1);
  EXPECT_EQ(out["reasons"][0]["message"], "control point 1 missed: shadowed from the projector");

  body["control_point_visibility"] = {"visible", "hidden"};  // not a state
  auto r = post("/v1/verify", body.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/control_point_visibility/1");
}

// The shelf scanned 0.6 mm above its CAD place, the control points' thresholds wide open: the
// pose holds to the three sound plates, and the shelf's face is named, 0.6 mm off (the scan
// outside the CAD), with its threshold; the sound part has no such reason, and 0 turns it off.
TEST_F(Verify, AFaceOffItsPlaceIsNamed) {
  auto face_reasons = [](const nlohmann::json& out) {
    nlohmann::json r = nlohmann::json::array();
    for (const auto& reason : out["reasons"])
      if (reason["kind"] == "face_offset") r.push_back(reason);
    return r;
  };
  nlohmann::json body = request(plates(40.6), known_T());
  body["initial_transform"] = geom::encode_transform(known_T());
  body["thresholds"] = {{"local_rmse_mm", 5}, {"global_rmse_mm", 5}};
  auto out = verify(body);
  auto faces = face_reasons(out);
  ASSERT_EQ(faces.size(), 1u) << out["reasons"];
  EXPECT_EQ(out["verdict"], "flagged");
  EXPECT_EQ(faces[0]["threshold"], "max_face_offset_mm");
  EXPECT_EQ(faces[0]["limit"], 0.3);
  EXPECT_NEAR(faces[0]["value"].get<double>(), 0.6, 0.05);
  EXPECT_NE(faces[0]["message"].get<std::string>().find("inside the scan"), std::string::npos) << faces[0]["message"];

  body["thresholds"]["max_face_offset_mm"] = 0;
  EXPECT_TRUE(face_reasons(verify(body)).empty());
  EXPECT_TRUE(face_reasons(verify(request(plates(), known_T()))).empty());
}

// Around the base's control point (60, 50, 0) the scan holds one stripe only (the line y = 50
// within 25 mm of it): its points fix no plane of their own, so the point is measured on the
// CAD's face there moved onto them (on_model_faces) and lands where T puts it, not missed.
TEST_F(Verify, APointWhoseScanFixesNoPlaneIsMeasuredOnTheCadsFace) {
  geom::PointCloud scan = sample(plates(), 1.5, 0.4), sparse;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const geom::Vec3& q = scan.points[i];
    const bool near_point = q.z() < 1 && std::hypot(q.x() - 60, q.y() - 50) < 25;
    if (near_point && std::abs(q.y() - 50) > 0.5) continue;
    sparse.points.push_back(q), sparse.normals.push_back(scan.normals[i]);
  }
  nlohmann::json body = request(plates(), known_T());
  body["scan"] = {{"cloud", store(cloud::encode_ply(geom::transformed(sparse, known_T())))}};
  const auto out = verify(body);
  const auto& cp = out["control_points"][0];
  ASSERT_FALSE(cp["missed"].get<bool>()) << cp;
  EXPECT_EQ(cp.value("on_model_faces", false), true) << cp;
  EXPECT_LT(cp["deviation_mm"].get<double>(), 0.05);
  expect_point(cp["translated"], known_T() * frames()[0].weld, 0.05);
  EXPECT_FALSE(out["control_points"][1].contains("on_model_faces"));  // the shelf's scan fixes its plane
}

// uncertainty_mm is each measured point's 1σ across the seam from the scan's noise: small at
// σ 0.02 mm, 2–6 × larger with 4 × the noise (2.4 and 3.6 here: the probe's cylinder and the
// pose's share do not scale alike), and a reason (kind uncertain, naming its point
// and threshold) once above thresholds.max_uncertainty_mm; a negative limit is a 422 at it.
TEST_F(Verify, EachMeasuredPointSaysHowWellTheScanPlacesIt) {
  auto noisy_request = [&](double sigma) {
    geom::PointCloud scan = sample(plates(), 1.5, 0.4);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0, sigma);
    for (std::size_t i = 0; i < scan.points.size(); ++i) scan.points[i] += g(rng) * scan.normals[i];
    nlohmann::json body = request(plates(), known_T());
    body["scan"] = {{"cloud", store(cloud::encode_ply(geom::transformed(scan, known_T())))}};
    return body;
  };
  auto uncertainties = [](const nlohmann::json& out) {
    std::vector<double> u;
    for (const auto& cp : out["control_points"]) u.push_back(cp.at("uncertainty_mm").get<double>());
    return u;
  };
  const auto low = uncertainties(verify(noisy_request(0.02)));
  auto body = noisy_request(0.08);
  const auto out = verify(body);
  const auto high = uncertainties(out);
  std::printf("uncertainty at σ 0.02: %.4f %.4f mm; at σ 0.08: %.4f %.4f mm\n", low.at(0), low.at(1), high.at(0), high.at(1));
  ASSERT_EQ(low.size(), 2u);
  ASSERT_EQ(high.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    EXPECT_GT(low[k], 0.0);
    EXPECT_LT(low[k], 0.07);
    EXPECT_GT(high[k] / low[k], 2.0);
    EXPECT_LT(high[k] / low[k], 6.0);
  }
  EXPECT_EQ(out["verdict"], "proceed") << out["reasons"];

  body["thresholds"] = {{"max_uncertainty_mm", 0.5 * std::min(high[0], high[1])}};
  const auto strict = verify(body);
  EXPECT_EQ(strict["verdict"], "flagged");
  int uncertain = 0;
  for (const auto& r : strict["reasons"]) {
    if (r["kind"] != "uncertain") continue;
    ++uncertain;
    EXPECT_EQ(r["threshold"], "max_uncertainty_mm");
    EXPECT_DOUBLE_EQ(r["value"].get<double>(), high[r["control_point"].get<std::size_t>()]);
  }
  EXPECT_EQ(uncertain, 2);

  body["thresholds"] = {{"max_uncertainty_mm", -0.1}};
  auto r = post("/v1/verify", body.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/thresholds/max_uncertainty_mm");
}

}  // namespace
}  // namespace seampath::contract
