// Contract of POST /v1/register (issue 5 point 1 and 6): a known T recovered from a cloud and from
// a scanned mesh, the scan surface cached, weak directions reported, no overlap as a result, and
// every bad input a problem that names its member.
#include "registration_fixture.hpp"

namespace seampath::contract {
namespace {

class Register : public RegistrationContract {
 protected:
  // The CAD sample (2 mm grid) and the scan of the same plates (1.5 mm grid, other offset) moved by T.
  void SetUp() override {
    RegistrationContract::SetUp();
    cad_ = store(cloud::encode_ply(sample(plates(), 2.0, 1.0)));
    scan_ = store(cloud::encode_ply(geom::transformed(sample(plates(), 1.5, 0.4), known_T())));
  }
  nlohmann::json request(const std::string& scan_key, const std::string& scan_id) const {
    return {{"cad_sample", cad_}, {"scan", {{scan_key, scan_id}}}};
  }
  http::ClientResponse register_scan(const nlohmann::json& body) { return post("/v1/register", body.dump()); }
  std::string cad_, scan_;
};

void expect_recovers_known_T(const http::ClientResponse& r) {
  ASSERT_EQ(r.status, 200u) << r.body;
  ASSERT_TRUE(matches_schema(r.body, "registration-icp-result.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  EXPECT_TRUE(out["converged"]) << out["stop_message"];
  const auto [deg, mm] = pose_error(*geom::decode_transform(out["transform"]), known_T());
  EXPECT_LT(deg, 0.05);
  EXPECT_LT(mm, 0.05);
  EXPECT_GT(out["fitness"].get<double>(), 0.95);
  EXPECT_LT(out["rmse_mm"].get<double>(), 0.1);  // not 0 on exact data: see the edge bias in registration_verify_test
  EXPECT_TRUE(out["conditioning"]["weak"].empty()) << out["conditioning"];
}

TEST_F(Register, EveryMethodRecoversTheKnownTransformFromACloud) {
  for (const char* method : {"point_to_plane", "symmetric", "point_to_point"}) {
    SCOPED_TRACE(method);
    nlohmann::json body = request("cloud", scan_);
    body["method"] = method;
    body["options"] = {{"max_iterations", 200}};  // point-to-point converges slowly on flat plates
    expect_recovers_known_T(register_scan(body));
  }
  nlohmann::json body = request("cloud", scan_);  // point-to-plane on the scan's own normals
  body["options"] = {{"plane", "scan"}};
  expect_recovers_known_T(register_scan(body));
}

TEST_F(Register, RecoversTheKnownTransformFromAScannedMeshAndCachesTheSurface) {
  const std::string mesh = store(cloud::encode_ply(geom::transformed(triangulate(plates(), 40), known_T())));
  auto r = register_scan(request("mesh", mesh));
  expect_recovers_known_T(r);
  auto inputs = nlohmann::json::parse(r.body)["inputs"];
  EXPECT_TRUE(inputs["scan_mesh"]);
  EXPECT_FALSE(inputs["scan_cached"]);
  EXPECT_EQ(inputs["cad_points"], sample(plates(), 2.0, 1.0).points.size());
  EXPECT_TRUE(inputs["cad_normals"]);

  r = register_scan(request("mesh", mesh));
  expect_recovers_known_T(r);
  inputs = nlohmann::json::parse(r.body)["inputs"];
  EXPECT_TRUE(inputs["scan_cached"]);
  EXPECT_EQ(nlohmann::json::parse(r.body)["timing_ms"]["surface"], 0.0);
  // The same artifact read as a cloud is another surface.
  EXPECT_FALSE(nlohmann::json::parse(register_scan(request("cloud", mesh)).body)["inputs"]["scan_cached"]);

  start({"--surface-cache", "0"});
  cad_ = store(cloud::encode_ply(sample(plates(), 2.0, 1.0)));
  const std::string again = store(cloud::encode_ply(geom::transformed(triangulate(plates(), 40), known_T())));
  register_scan(request("mesh", again));
  EXPECT_FALSE(nlohmann::json::parse(register_scan(request("mesh", again)).body)["inputs"]["scan_cached"]);
}

TEST_F(Register, ADenseCloudIsMeasuredThroughSurfelsAndTheThresholdIsConfigurable) {
  // The default threshold (250k points) leaves this 9k-point scan as it is.
  auto r = register_scan(request("cloud", scan_));
  expect_recovers_known_T(r);
  auto inputs = nlohmann::json::parse(r.body)["inputs"];
  EXPECT_EQ(inputs["scan_surfels"], 0);
  EXPECT_EQ(inputs["scan_surfel_mm"], 0.0);
  // A service told to reduce clouds of ≥ 1000 points: fewer surfels than points, the same pose.
  start({"--surfel-min-points", "1000", "--surfel-points", "4"});
  r = register_scan(request("cloud", scan_));
  expect_recovers_known_T(r);
  inputs = nlohmann::json::parse(r.body)["inputs"];
  const auto surfels = inputs["scan_surfels"].get<std::size_t>(), points = inputs["scan_points"].get<std::size_t>();
  EXPECT_EQ(points, sample(plates(), 1.5, 0.4).points.size());  // the scan as given
  EXPECT_GT(surfels, points / 12);
  EXPECT_LT(surfels, points / 2);
  EXPECT_GT(inputs["scan_surfel_mm"].get<double>(), 1.5);  // coarser than the 1.5 mm grid
}

TEST_F(Register, IcpIteratesOnAUniformSubsampleOfSamplePointsAndReportsIt) {
  const std::size_t cad_points = sample(plates(), 2.0, 1.0).points.size();
  ASSERT_GT(cad_points, 2000u);
  nlohmann::json body = request("cloud", scan_);
  body["options"] = {{"sample_points", 1000}};
  auto r = register_scan(body);
  expect_recovers_known_T(r);
  auto out = nlohmann::json::parse(r.body);
  const auto used = out["sample_points"].get<std::size_t>();
  EXPECT_LE(used, 1000u);  // every k-th point (k = ceil(n / 1000)): more than half of 1000
  EXPECT_GT(used, 500u);
  EXPECT_LE(out["correspondences"].get<std::size_t>(), used);
  EXPECT_NEAR(out["fitness"].get<double>(), out["correspondences"].get<double>() / static_cast<double>(used), 1e-12);

  body["options"] = {{"sample_points", 0}};  // the whole sample
  r = register_scan(body);
  expect_recovers_known_T(r);
  out = nlohmann::json::parse(r.body);
  EXPECT_EQ(out["sample_points"], cad_points);
  EXPECT_EQ(out["inputs"]["cad_points"], cad_points);
}

TEST_F(Register, AStraightSeamOnTwoPlatesIsReportedAsWeakAlongTheSeam) {
  // Base and one wall only: nothing stops the part sliding along their seam, the x axis.
  const std::vector<Plate> l_shape = {plates()[0], plates()[2]};
  cad_ = store(cloud::encode_ply(sample(l_shape, 2.0, 1.0)));
  const std::string scan = store(cloud::encode_ply(sample(l_shape, 1.5, 0.4)));
  auto r = register_scan(request("cloud", scan));
  ASSERT_EQ(r.status, 200u) << r.body;
  ASSERT_TRUE(matches_schema(r.body, "registration-icp-result.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  const auto& weak = out["conditioning"]["weak"];
  ASSERT_FALSE(weak.empty()) << out["conditioning"];
  EXPECT_EQ(weak[0]["kind"], "translation");
  EXPECT_NEAR(std::abs(weak[0]["axis"][0].get<double>()), 1.0, 1e-3);
  EXPECT_LT(weak[0]["ratio"].get<double>(), 0.05);
  ASSERT_FALSE(out["warnings"].empty());
  EXPECT_NE(out["warnings"][0].get<std::string>().find("weakly constrained"), std::string::npos);

  // With freeze_weak_directions the pose keeps its nominal x while y and z are measured.
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(3, 0.5, 0.5);
  nlohmann::json body = request("cloud", store(cloud::encode_ply(geom::transformed(sample(l_shape, 1.5, 0.4), moved))));
  body["options"] = {{"freeze_weak_directions", true}};
  r = register_scan(body);
  ASSERT_EQ(r.status, 200u) << r.body;
  const Eigen::Vector3d t = geom::decode_transform(nlohmann::json::parse(r.body)["transform"])->translation();
  EXPECT_NEAR(t.x(), 0.0, 0.05);
  EXPECT_NEAR(t.y(), 0.5, 0.05);
  EXPECT_NEAR(t.z(), 0.5, 0.05);
}

TEST_F(Register, AScanOneMetreAwayIsANoOverlapResultNotAnError) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1000, 0, 0);
  const std::string scan = store(cloud::encode_ply(geom::transformed(sample(plates(), 1.5, 0.4), far)));
  auto r = register_scan(request("cloud", scan));
  ASSERT_EQ(r.status, 200u) << r.body;
  ASSERT_TRUE(matches_schema(r.body, "registration-icp-result.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  EXPECT_FALSE(out["converged"]);
  EXPECT_EQ(out["stop_reason"], "no_overlap");
  EXPECT_EQ(out["correspondences"], 0);
  EXPECT_EQ(out["fitness"], 0.0);
}

// A 422 (or `status`) problem whose first error points at `pointer`.
::testing::AssertionResult points_at(const http::ClientResponse& r, unsigned status, const std::string& pointer) {
  if (auto p = is_problem(r, status); !p) return p;
  const auto body = nlohmann::json::parse(r.body);
  if (!body.contains("errors")) return ::testing::AssertionFailure() << "no errors[]: " << r.body;
  if (body["errors"][0]["pointer"] != pointer) return ::testing::AssertionFailure() << "pointer: " << r.body;
  return ::testing::AssertionSuccess();
}

TEST_F(Register, MissingArtifactsAre404sNamingTheMember) {
  const std::string none = "sha256:" + std::string(64, '0');
  EXPECT_TRUE(points_at(register_scan({{"cad_sample", none}, {"scan", {{"cloud", scan_}}}}), 404, "/cad_sample"));
  EXPECT_TRUE(points_at(register_scan(request("cloud", none)), 404, "/scan/cloud"));
  EXPECT_TRUE(points_at(register_scan(request("mesh", none)), 404, "/scan/mesh"));
}

TEST_F(Register, BadMembersAre422sNamingTheMember) {
  nlohmann::json body = request("cloud", scan_);
  body["method"] = "point_to_line";
  EXPECT_TRUE(points_at(register_scan(body), 422, "/method"));

  body = request("cloud", scan_);
  body["scan"]["mesh"] = scan_;  // both: exactly one is allowed
  EXPECT_TRUE(is_problem(register_scan(body), 422));

  body = request("cloud", scan_);
  body["options"] = {{"max_correspondence_mm", 0}};
  EXPECT_TRUE(points_at(register_scan(body), 422, "/options/max_correspondence_mm"));

  body = request("cloud", scan_);
  body["options"] = {{"plane", "model"}};
  EXPECT_TRUE(points_at(register_scan(body), 422, "/options/plane"));

  body = request("cloud", scan_);
  body["options"] = {{"sample_points", -1}};
  EXPECT_TRUE(points_at(register_scan(body), 422, "/options/sample_points"));

  body = request("cloud", scan_);  // a shear: not a rigid transform
  body["initial_transform"] = {{1, 0.1, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  EXPECT_TRUE(points_at(register_scan(body), 422, "/initial_transform"));
}

TEST_F(Register, UnusableCloudsAre422sNamingTheArtifact) {
  const std::string empty = store("ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n");
  EXPECT_TRUE(points_at(register_scan(request("cloud", empty)), 422, "/scan/cloud"));
  EXPECT_TRUE(points_at(register_scan({{"cad_sample", empty}, {"scan", {{"cloud", scan_}}}}), 422, "/cad_sample"));
  EXPECT_TRUE(points_at(register_scan(request("cloud", store("not a cloud at all", "text/plain"))), 422, "/scan/cloud"));
  EXPECT_TRUE(points_at(register_scan(request("mesh", scan_)), 422, "/scan/mesh"));  // a cloud has no triangles

  geom::PointCloud tiny = sample(plates(), 2.0, 1.0);
  tiny.points.resize(5), tiny.normals.resize(5);
  auto r = register_scan(request("cloud", store(cloud::encode_ply(tiny))));
  ASSERT_TRUE(points_at(r, 422, "/scan/cloud"));
  EXPECT_EQ(nlohmann::json::parse(r.body)["type"], "urn:seampath:problem:too-few-points");

  // Points with a NaN coordinate are dropped and counted, the rest registered.
  geom::PointCloud holes = geom::transformed(sample(plates(), 1.5, 0.4), known_T());
  for (std::size_t i = 0; i < holes.points.size(); i += 100) holes.points[i].x() = std::nan("");
  r = register_scan(request("cloud", store(cloud::encode_ply(holes))));
  expect_recovers_known_T(r);
  EXPECT_EQ(nlohmann::json::parse(r.body)["inputs"]["scan_dropped_non_finite"], (holes.points.size() + 99) / 100);

  // The CAD sample written in metres against a scan in mm: 1000× smaller, a likely unit error.
  geom::PointCloud metres = sample(plates(), 2.0, 1.0);
  for (auto& p : metres.points) p *= 1e-3;
  r = register_scan({{"cad_sample", store(cloud::encode_ply(metres))}, {"scan", {{"cloud", scan_}}}});
  ASSERT_TRUE(points_at(r, 422, "/cad_sample"));
  EXPECT_EQ(nlohmann::json::parse(r.body)["type"], "urn:seampath:problem:unit-mismatch");
}

TEST_F(Register, CloudsBeyondMaxPointsAre413s) {
  start({"--max-points", "1000"});
  cad_ = store(cloud::encode_ply(sample(plates(), 2.0, 1.0)));
  EXPECT_TRUE(points_at(register_scan(request("cloud", cad_)), 413, "/cad_sample"));
}

}  // namespace
}  // namespace seampath::contract
