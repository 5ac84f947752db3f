// Contract of the cad service (issue 3): every route, its error cases, responses against proto-json,
// geometry checked against values computed by hand for boxes.
#include <cmath>
#include <cstring>
#include <filesystem>

#include "service_test.hpp"
#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/artifacts/sha256.hpp"

namespace seampath::contract {
namespace {

// ASCII STL of the axis-aligned box [lo, hi] as 12 triangles (outward normals, CCW).
std::string box_facets(std::array<double, 3> lo, std::array<double, 3> hi) {
  const double x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0], y1 = hi[1], z1 = hi[2];
  const double v[8][3] = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                          {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string out;
  for (const auto& t : f) {
    out += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) out += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
    out += "  endloop\n endfacet\n";
  }
  return out;
}
std::string stl(const std::string& facets) { return "solid box\n" + facets + "endsolid box\n"; }
const std::string kCube = stl(box_facets({0, 0, 0}, {10, 10, 10}));
// The cube with a 1×1×20 tower at its corner: the bounding box top (z = 20) lies above the cube's top.
const std::string kCubeTower = stl(box_facets({0, 0, 0}, {10, 10, 10}) + box_facets({0, 0, 10}, {1, 1, 20}));

void expect_point(const nlohmann::json& j, double x, double y, double z, double tol = 1e-9) {
  ASSERT_TRUE(j.is_array() && j.size() == 3) << j;
  EXPECT_NEAR(j[0].get<double>(), x, tol);
  EXPECT_NEAR(j[1].get<double>(), y, tol);
  EXPECT_NEAR(j[2].get<double>(), z, tol);
}

nlohmann::json ray(std::array<double, 3> o, std::array<double, 3> d) { return {{"origin", o}, {"direction", d}}; }

class CadContract : public ServiceTest {
 protected:
  CadContract() : ServiceTest("cad", "--artifacts-dir", {}) {}
  std::string load(const std::string& mesh, const std::string& query = "") {
    auto r = post("/v1/meshes" + query, mesh, "model/stl");
    EXPECT_EQ(r.status, 201u) << r.body;
    return nlohmann::json::parse(r.body, nullptr, false).value("mesh_id", "");
  }
};

TEST_F(CadContract, LoadsAnStlSoupIntoAWeldedMeshInMillimetres) {
  auto r = post("/v1/meshes", kCube, "model/stl");
  ASSERT_EQ(r.status, 201u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-mesh-summary.schema.json"));
  auto s = nlohmann::json::parse(r.body);
  EXPECT_EQ(s["mesh_id"], artifacts::sha256_hex(kCube) + "-mm-stl");
  EXPECT_EQ(s["artifact"], "sha256:" + artifacts::sha256_hex(kCube));
  EXPECT_EQ(s["vertices"], 8);
  EXPECT_EQ(s["triangles"], 12);
  EXPECT_EQ(s["boundary_edges"], 0);
  expect_point(s["bbox"]["min"], 0, 0, 0);
  expect_point(s["bbox"]["max"], 10, 10, 10);
  EXPECT_EQ(r.headers.get("location"), "/v1/meshes/" + s["mesh_id"].get<std::string>());

  auto metres = nlohmann::json::parse(post("/v1/meshes?units=m", kCube, "model/stl").body);
  EXPECT_EQ(metres["mesh_id"], artifacts::sha256_hex(kCube) + "-m-stl");  // other units, other mesh
  expect_point(metres["bbox"]["max"], 10000, 10000, 10000);
}

TEST_F(CadContract, LoadsAStoredArtifactByJsonAndSummarisesById) {
  load(kCube);  // stores the artifact
  const std::string artifact = "sha256:" + artifacts::sha256_hex(kCube);
  auto r = post("/v1/meshes", nlohmann::json{{"artifact", artifact}, {"units", "in"}, {"format", "stl"}}.dump());
  ASSERT_EQ(r.status, 201u) << r.body;
  const std::string id = nlohmann::json::parse(r.body)["mesh_id"];
  EXPECT_EQ(id, artifacts::sha256_hex(kCube) + "-in-stl");
  auto g = client_for(*service_).request(http::Method::get, "/v1/meshes/" + id);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->status, 200u);
  EXPECT_TRUE(matches_schema(g->body, "cad-mesh-summary.schema.json"));
  expect_point(nlohmann::json::parse(g->body)["bbox"]["max"], 254, 254, 254);
}

TEST_F(CadContract, APoseInTheRequestPlacesTheLibraryPartInTheCell) {
  load(kCube);
  const std::string artifact = "sha256:" + artifacts::sha256_hex(kCube);
  // 90° about z (q = [cos 45°, 0, 0, sin 45°]), then 100 mm along x: the 10 mm cube [0,10]³ goes
  // to x ∈ [90, 100], y ∈ [0, 10], z ∈ [0, 10] (by hand: (x, y) → (−y + 100, x)).
  const double c = std::sqrt(0.5);
  const nlohmann::json pose = {{"position", {100, 0, 0}}, {"quaternion", {c, 0, 0, c}}};
  auto r = post("/v1/meshes", nlohmann::json{{"artifact", artifact}, {"pose", pose}}.dump());
  ASSERT_EQ(r.status, 201u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-mesh-summary.schema.json"));
  const auto s = nlohmann::json::parse(r.body);
  const std::string id = s["mesh_id"];
  EXPECT_EQ(id.substr(0, 67), artifacts::sha256_hex(kCube) + "-mm");
  EXPECT_EQ(id.substr(67, 4), "-at-");
  expect_point(s["bbox"]["min"], 90, 0, 0, 1e-9);
  expect_point(s["bbox"]["max"], 100, 10, 10, 1e-9);
  // The id alone rebuilds the placed mesh (from the stored pose), and picking sees it placed.
  auto g = client_for(*service_).request(http::Method::get, "/v1/meshes/" + id);
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200u) << g->body;
  expect_point(nlohmann::json::parse(g->body)["bbox"]["max"], 100, 10, 10, 1e-9);
  auto p = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", {ray({95, 5, 50}, {0, 0, -1})}}}.dump());
  ASSERT_EQ(p.status, 200u) << p.body;
  expect_point(nlohmann::json::parse(p.body)["hits"][0]["p2"], 95, 5, 10, 1e-9);
  // The same placement, written with the opposite quaternion sign, is the same mesh.
  const nlohmann::json flipped = {{"position", {100, 0, 0}}, {"quaternion", {-c, 0, 0, -c}}};
  auto r2 = post("/v1/meshes", nlohmann::json{{"artifact", artifact}, {"pose", flipped}}.dump());
  ASSERT_EQ(r2.status, 201u) << r2.body;
  EXPECT_EQ(nlohmann::json::parse(r2.body)["mesh_id"], id);
  // A non-unit quaternion is a field problem.
  const nlohmann::json bad = {{"position", {0, 0, 0}}, {"quaternion", {2, 0, 0, 0}}};
  auto r3 = post("/v1/meshes", nlohmann::json{{"artifact", artifact}, {"pose", bad}}.dump());
  EXPECT_EQ(r3.status, 422u) << r3.body;
  EXPECT_NE(r3.body.find("/pose/quaternion"), std::string::npos) << r3.body;
}

TEST_F(CadContract, PickGivesBoxEntryAndExactHit) {
  const std::string id = load(kCubeTower);
  nlohmann::json camera = {{"pose", {{"position", {5, 5, 100}}, {"quaternion", {0, 1, 0, 0}}}},  // z down
                           {"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}};
  nlohmann::json body = {{"rays", {ray({5, 5, 100}, {0, 0, -1}), ray({50, 50, 100}, {0, 0, -1}),
                                   {{"pixel", {320, 240}}, {"camera", camera}}, ray({-30, 5, 5}, {2, 0, 0})}}};
  auto r = post("/v1/meshes/" + id + "/pick", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-pick-response.schema.json"));
  auto hits = nlohmann::json::parse(r.body)["hits"];
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_EQ(hits[0]["hit"], true);
  expect_point(hits[0]["p1"], 5, 5, 30);  // enters the bounding box (top z = 20) grown by 10 mm
  expect_point(hits[0]["p2"], 5, 5, 10);  // hits the cube's top face
  expect_point(hits[0]["normal"], 0, 0, 1);
  EXPECT_NEAR(hits[0]["distance"].get<double>(), 90, 1e-9);
  EXPECT_EQ(hits[1], nlohmann::json({{"hit", false}}));
  expect_point(hits[2]["p2"], 5, 5, 10, 1e-6);  // the principal point looks straight down
  expect_point(hits[3]["p1"], -10, 5, 5);       // from the side (the box's face x = 0), a non-unit direction
  expect_point(hits[3]["p2"], 0, 5, 5);
  expect_point(hits[3]["normal"], -1, 0, 0);
}

TEST_F(CadContract, BinaryRaysGiveTheSameHitsAsJson) {
  const std::string id = load(kCubeTower);
  const double rays[2][6] = {{5, 5, 100, 0, 0, -1}, {-30, 5, 5, 2, 0, 0}};
  std::string binary(reinterpret_cast<const char*>(rays), sizeof rays);
  auto b = post("/v1/meshes/" + id + "/pick", binary, "application/vnd.seampath.rays");
  auto j = post("/v1/meshes/" + id + "/pick",
                nlohmann::json{{"rays", {ray({5, 5, 100}, {0, 0, -1}), ray({-30, 5, 5}, {2, 0, 0})}}}.dump());
  ASSERT_EQ(b.status, 200u) << b.body;
  EXPECT_TRUE(matches_schema(b.body, "cad-pick-response.schema.json"));
  EXPECT_EQ(nlohmann::json::parse(b.body), nlohmann::json::parse(j.body));
  EXPECT_TRUE(is_problem(post("/v1/meshes/" + id + "/pick", binary.substr(0, 47), "application/vnd.seampath.rays"), 400));
  const double zero[6] = {0, 0, 5, 0, 0, 0};
  auto z = post("/v1/meshes/" + id + "/pick", std::string(reinterpret_cast<const char*>(zero), sizeof zero),
                "application/vnd.seampath.rays");
  ASSERT_TRUE(is_problem(z, 422));
  EXPECT_EQ(nlohmann::json::parse(z.body)["errors"][0]["pointer"], "/rays/0/direction");
}

TEST_F(CadContract, PickRejectsZeroDirectionsAndNonUnitQuaternions) {
  const std::string id = load(kCube);
  auto zero = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", {ray({0, 0, 5}, {0, 0, 0})}}}.dump());
  ASSERT_TRUE(is_problem(zero, 422));
  EXPECT_EQ(nlohmann::json::parse(zero.body)["errors"][0]["pointer"], "/rays/0/direction");
  nlohmann::json camera = {{"pose", {{"position", {0, 0, 0}}, {"quaternion", {0.5, 0, 0, 0}}}},
                           {"fx", 1}, {"fy", 1}, {"cx", 0}, {"cy", 0}};
  auto quat = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", {{{"pixel", {0, 0}}, {"camera", camera}}}}}.dump());
  ASSERT_TRUE(is_problem(quat, 422));
  EXPECT_EQ(nlohmann::json::parse(quat.body)["errors"][0]["pointer"], "/rays/0/camera/pose/quaternion");
  EXPECT_TRUE(is_problem(post("/v1/meshes/" + id + "/pick", R"({"rays": []})"), 422));
  EXPECT_TRUE(is_problem(post("/v1/meshes/" + id + "/pick", R"({"rays": [)"), 400));
  EXPECT_TRUE(is_problem(post("/v1/meshes/" + id + "/pick", R"({"rays": []})", "text/plain"), 415));
}

// DESIGN.md §3: a hit on an outer face (here the cube's top, the top of its bounding box) still
// gets an approach point: p1 lies on the box grown by the clearance, so u runs along the ray.
TEST_F(CadContract, PicksOnOuterFacesGiveAPathInBothModes) {
  const std::string id = load(kCube);
  const nlohmann::json rays = {ray({2, 5, 100}, {0, 0, -1}), ray({8, 5, 100}, {0, 0, -1})};
  struct Case {
    nlohmann::json approach;
    double approach_z;
  };
  for (const Case& c : {Case{nlohmann::json::object(), 20}, Case{{{"mode", "bbox"}, {"clearance_mm", 5}}, 15},
                        Case{{{"mode", "offset"}, {"offset_mm", 30}}, 40}}) {
    nlohmann::json body = {{"rays", rays}};
    if (!c.approach.empty()) body["approach"] = c.approach;
    auto r = post("/v1/meshes/" + id + "/path", body.dump());
    ASSERT_EQ(r.status, 200u) << c.approach.dump() << ": " << r.body;
    EXPECT_TRUE(matches_schema(r.body, "cad-path-response.schema.json"));
    const auto cps = nlohmann::json::parse(r.body)["control_points"];
    ASSERT_EQ(cps.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const double x = k == 0 ? 2 : 8;
      expect_point(cps[k]["weld"]["position"], x, 5, 10);
      expect_point(cps[k]["approach"]["position"], x, 5, c.approach_z);
      expect_point(cps[k]["u"], 0, 0, c.approach.value("clearance_mm", 10.0) * -1);
    }
  }
  auto bad = post("/v1/meshes/" + id + "/path",
                  nlohmann::json{{"rays", rays}, {"approach", {{"clearance_mm", 0}}}}.dump());
  ASSERT_TRUE(is_problem(bad, 422));
  EXPECT_EQ(nlohmann::json::parse(bad.body)["errors"][0]["pointer"], "/approach/clearance_mm");
  // A zero u can only come from points given as they are, and is refused there, with its pointer.
  auto zero = post("/v1/meshes/" + id + "/path",
                   nlohmann::json{{"points", {{{"p1", {2, 5, 30}}, {"p2", {2, 5, 10}}}, {{"p1", {8, 5, 10}}, {"p2", {8, 5, 10}}}}}}.dump());
  ASSERT_TRUE(is_problem(zero, 422));
  EXPECT_EQ(nlohmann::json::parse(zero.body)["errors"][0]["pointer"], "/points/1");
  // The pick route takes the clearance too.
  auto pick = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}, {"clearance_mm", 2.5}}.dump());
  ASSERT_EQ(pick.status, 200u) << pick.body;
  expect_point(nlohmann::json::parse(pick.body)["hits"][0]["p1"], 2, 5, 12.5);
  for (const double clearance : {0.0, -1.0, 1e6}) {
    auto refused = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}, {"clearance_mm", clearance}}.dump());
    ASSERT_TRUE(is_problem(refused, 422)) << clearance;
    EXPECT_EQ(nlohmann::json::parse(refused.body)["errors"][0]["pointer"], "/clearance_mm");
  }
}

// A stripe scan's mesh as the scan service writes it (ASCII here): a floor z = 0 (y ∈ [0, 40])
// and a wall y = 0 (z ∈ [0, 40]) meeting at the corner line y = z = 0, both sampled as stripes
// x = 0, 4, …, 40 with a point every 0.5 mm across them, the corner point once per stripe. Faces
// only between the first two stripes at the far end of the floor (y ≥ 36), so that the file loads
// as a mesh; every other vertex is in no triangle, as at a real scan's seam.
std::string stripe_scan_ply() {
  std::vector<std::array<double, 3>> v;
  for (int s = 0; s <= 10; ++s) {
    const double x = 4.0 * s;
    v.push_back({x, 0, 0});
    for (int k = 1; k <= 80; ++k) v.push_back({x, 0.5 * k, 0});  // floor
    for (int k = 1; k <= 80; ++k) v.push_back({x, 0, 0.5 * k});  // wall
  }
  // Stripe s's floor point k is vertex 161·s + k: triangles between stripes 0 and 1 for k ≥ 72.
  std::vector<std::array<int, 3>> f;
  for (int k = 72; k < 80; ++k) {
    f.push_back({k, 161 + k, 161 + k + 1});
    f.push_back({k, 161 + k + 1, k + 1});
  }
  std::string out = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(v.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(f.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : v) out += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& t : f) out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return out;
}

// Online picking on a scan (issue 15): rays aimed at the corner line miss the triangles, which lie
// far from it, but meet the surface the points give, at the corner. By hand: the ray from
// (x, 30, 30) along (0, −1, −1) passes through the corner point (x, 0, 0), so p2 = (x, 0, 0); the
// points' box [0, 40]³ grown by 10 is left going back along (0, 1, 1) at y = z = 50, so
// p1 = (x, 50, 50), and |p2 − origin| = 30√2.
TEST_F(CadContract, PicksOnAScansPointsFindTheCornerTheTrianglesMiss) {
  auto loaded = post("/v1/meshes?format=ply", stripe_scan_ply(), "application/octet-stream");
  ASSERT_EQ(loaded.status, 201u) << loaded.body;
  const auto summary = nlohmann::json::parse(loaded.body);
  EXPECT_EQ(summary["triangles"], 16);
  EXPECT_EQ(summary["vertices"], 18);  // loading keeps only what the triangles use: 9 + 9
  const std::string id = summary["mesh_id"];
  // Between stripes (x = 22, 14) and on one (x = 20).
  const nlohmann::json rays = {ray({22, 30, 30}, {0, -1, -1}), ray({14, 30, 30}, {0, -2, -2}), ray({20, 30, 30}, {0, -1, -1})};

  auto triangles = post("/v1/meshes/" + id + "/path", nlohmann::json{{"rays", rays}}.dump());
  ASSERT_TRUE(is_problem(triangles, 422)) << triangles.body;
  EXPECT_EQ(nlohmann::json::parse(triangles.body)["errors"][0]["pointer"], "/rays/0");
  auto explicit_triangles = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}, {"surface", "triangles"}}.dump());
  ASSERT_EQ(explicit_triangles.status, 200u) << explicit_triangles.body;
  for (const auto& h : nlohmann::json::parse(explicit_triangles.body)["hits"]) EXPECT_EQ(h, nlohmann::json({{"hit", false}}));

  auto pick = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}, {"surface", "points"}}.dump());
  ASSERT_EQ(pick.status, 200u) << pick.body;
  EXPECT_TRUE(matches_schema(pick.body, "cad-pick-response.schema.json"));
  const auto hits = nlohmann::json::parse(pick.body)["hits"];
  ASSERT_EQ(hits.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const double x = rays[k]["origin"][0].get<double>();
    ASSERT_EQ(hits[k]["hit"], true) << k;
    expect_point(hits[k]["p2"], x, 0, 0, 0.05);  // on the corner line, to 0.05 mm
    expect_point(hits[k]["p1"], x, 50, 50, 0.05);
    EXPECT_NEAR(hits[k]["distance"].get<double>(), 30 * std::sqrt(2.0), 0.05);
    // The normal of the plane the ray crossed at the corner (the wall's or the floor's), or, where
    // both planes were fitted, their bisector: facing the ray's origin either way.
    const double ny = hits[k]["normal"][1].get<double>(), nz = hits[k]["normal"][2].get<double>(), r = std::sqrt(0.5);
    EXPECT_NEAR(hits[k]["normal"][0].get<double>(), 0, 1e-6);
    EXPECT_TRUE((std::abs(ny - 1) < 0.01 && std::abs(nz) < 0.01) || (std::abs(ny) < 0.01 && std::abs(nz - 1) < 0.01) ||
                (std::abs(ny - r) < 0.01 && std::abs(nz - r) < 0.01))
        << hits[k]["normal"];
  }

  // The path on the points: weld points on the corner, u along the ray (50√2 long).
  auto path = post("/v1/meshes/" + id + "/path", nlohmann::json{{"rays", rays}, {"surface", "points"}}.dump());
  ASSERT_EQ(path.status, 200u) << path.body;
  EXPECT_TRUE(matches_schema(path.body, "cad-path-response.schema.json"));
  const auto cps = nlohmann::json::parse(path.body)["control_points"];
  ASSERT_EQ(cps.size(), 3u);
  expect_point(cps[0]["weld"]["position"], 22, 0, 0, 0.05);
  expect_point(cps[1]["u"], 0, -50, -50, 0.1);
  // A ray that passes the points by is a miss on them too, with its pointer and why.
  auto miss = post("/v1/meshes/" + id + "/path",
                   nlohmann::json{{"rays", {rays[0], ray({100, 30, 30}, {0, -1, -1})}}, {"surface", "points"}}.dump());
  ASSERT_TRUE(is_problem(miss, 422)) << miss.body;
  const auto problem = nlohmann::json::parse(miss.body);
  EXPECT_EQ(problem["errors"][0]["pointer"], "/rays/1");
  EXPECT_NE(problem["errors"][0]["message"].get<std::string>().find("points"), std::string::npos) << miss.body;
  auto bad = post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}, {"surface", "cloud"}}.dump());
  ASSERT_TRUE(is_problem(bad, 422));
  EXPECT_EQ(nlohmann::json::parse(bad.body)["errors"][0]["pointer"], "/surface");
}

// The points are the file's, placed as the mesh is: the same scan placed 100 mm along x picks
// its corner at x + 100. They count against --max-triangles: 11 stripes of 161 points = 1771.
TEST_F(CadContract, PointsPicksFollowThePlacementAndTheirLimit) {
  start({"--max-triangles", "1000"});
  const std::string ply = stripe_scan_ply();
  ASSERT_EQ(post("/v1/meshes?format=ply", ply, "application/octet-stream").status, 201u);
  const nlohmann::json placed = {{"artifact", "sha256:" + artifacts::sha256_hex(ply)}, {"format", "ply"},
                                 {"pose", {{"position", {100, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}}};
  auto loaded = post("/v1/meshes", placed.dump());
  ASSERT_EQ(loaded.status, 201u) << loaded.body;
  const std::string id = nlohmann::json::parse(loaded.body)["mesh_id"];
  const nlohmann::json body = {{"rays", {ray({122, 30, 30}, {0, -1, -1})}}, {"surface", "points"}};
  auto refused = post("/v1/meshes/" + id + "/pick", body.dump());
  ASSERT_TRUE(is_problem(refused, 413)) << refused.body;
  EXPECT_NE(refused.body.find("1771 points"), std::string::npos) << refused.body;
  EXPECT_EQ(post("/v1/meshes/" + id + "/pick", nlohmann::json{{"rays", body["rays"]}}.dump()).status, 200u);  // triangles: 16

  start({"--max-triangles", "1771"});
  ASSERT_EQ(post("/v1/meshes?format=ply", ply, "application/octet-stream").status, 201u);
  ASSERT_EQ(post("/v1/meshes", placed.dump()).status, 201u);
  auto pick = post("/v1/meshes/" + id + "/pick", body.dump());
  ASSERT_EQ(pick.status, 200u) << pick.body;
  expect_point(nlohmann::json::parse(pick.body)["hits"][0]["p2"], 122, 0, 0, 0.05);
}

TEST_F(CadContract, PathFramesFollowTheMethod) {
  const std::string id = load(kCube);
  nlohmann::json body = {{"points", {{{"p1", {2, 5, 30}}, {"p2", {2, 5, 10}}}, {{"p1", {8, 5, 30}}, {"p2", {8, 5, 10}}}}}};
  auto r = post("/v1/meshes/" + id + "/path", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-path-response.schema.json"));
  auto cps = nlohmann::json::parse(r.body)["control_points"];
  ASSERT_EQ(cps.size(), 2u);
  // u = (0,0,−20) → x = (0,0,−1); q = (6,0,0) → y = (1,0,0); z = x × y = (0,−1,0). Matrix rows:
  const nlohmann::json expected = {{0, 1, 0}, {0, 0, -1}, {-1, 0, 0}};
  for (const auto& cp : cps) {
    for (int rr = 0; rr < 3; ++rr) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(cp["weld"]["matrix"][rr][c].get<double>(), expected[rr][c].get<double>(), 1e-12);
    }
  }
  expect_point(cps[0]["approach"]["position"], 2, 5, 30);
  expect_point(cps[0]["weld"]["position"], 2, 5, 10);
  expect_point(cps[1]["q"], 6, 0, 0);  // the last point reuses the previous q

  auto dup = post("/v1/meshes/" + id + "/path",
                  nlohmann::json{{"points", {{{"p1", {2, 5, 30}}, {"p2", {2, 5, 10}}}, {{"p1", {2, 5, 30}}, {"p2", {3, 5, 10}}}}}}.dump());
  ASSERT_TRUE(is_problem(dup, 422));
  EXPECT_EQ(nlohmann::json::parse(dup.body)["errors"][0]["pointer"], "/points/1");
  auto miss = post("/v1/meshes/" + id + "/path", nlohmann::json{{"rays", {ray({5, 5, 50}, {0, 0, -1}), ray({50, 5, 50}, {0, 0, -1})}}}.dump());
  ASSERT_TRUE(is_problem(miss, 422));
  EXPECT_EQ(nlohmann::json::parse(miss.body)["errors"][0]["pointer"], "/rays/1");
}

TEST_F(CadContract, VisibleSurfaceSeenFromAboveIsTheTopFace) {
  const std::string id = load(kCube);
  nlohmann::json body = {{"view", {{"orthographic", {{"direction", {0, 0, -1}}, {"width", 64}, {"height", 64}}}}},
                         {"max_points", 500}, {"seed", 7}, {"depth_image", true}};
  auto r = post("/v1/meshes/" + id + "/visible", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-visible-response.schema.json"));
  auto out = nlohmann::json::parse(r.body);
  EXPECT_EQ(out["count"], 500);
  EXPECT_NEAR(out["visible_area_mm2"].get<double>(), 100, 10);
  auto store = artifacts::open_artifacts_dir(dir_);
  ASSERT_TRUE(store);
  auto ply = (*store)->get(*artifacts::ArtifactId::parse(out["cloud"].get<std::string>()));
  ASSERT_TRUE(ply);
  const std::size_t header = ply->bytes.find("end_header\n");
  ASSERT_NE(header, std::string::npos);
  ASSERT_EQ(ply->bytes.size() - header - 11, 500u * 6 * sizeof(float));
  for (std::size_t i = 0; i < 500; ++i) {
    float v[6];
    std::memcpy(v, ply->bytes.data() + header + 11 + i * sizeof v, sizeof v);
    EXPECT_NEAR(v[2], 10.0f, 1e-4);  // on the top face
    EXPECT_NEAR(v[5], 1.0f, 1e-6);   // normal +z
  }
  auto png = (*store)->get(*artifacts::ArtifactId::parse(out["depth_image"].get<std::string>()));
  ASSERT_TRUE(png);
  EXPECT_EQ(png->bytes.substr(1, 3), "PNG");
}

// A camera looking straight down (camera x → +x, y → −y) or up (x → +x, y → +y) from `eye`:
// f = 100 px, 101² px, so ±20.2 mm at depth 40.
nlohmann::json camera(std::array<double, 3> eye, bool down) {
  const nlohmann::json q = down ? nlohmann::json{0, 1, 0, 0} : nlohmann::json{1, 0, 0, 0};  // 180° about x, or none
  return {{"perspective", {{"pose", {{"position", eye}, {"quaternion", q}}}, {"fx", 100}, {"fy", 100}, {"cx", 50}, {"cy", 50},
                           {"width", 101}, {"height", 101}}}};
}

TEST_F(CadContract, VisibleSurfaceOfSeveralViewsIsTheirUnionWithEachPointsState) {
  // The cube [0, 10]³ seen from (5, 5, 50) above (depth range 30–48 mm, a projector at
  // (30, 5, 50)) and from (5, 5, −40) below: the top and the bottom, 100 mm² each, every candidate
  // visible, so the area is exact. Probes 0.5 mm off the weld points towards their approach:
  //   0 (5, 5, 10.5) above the top: seen from above;
  //   1 (5, 5, −0.5) under the bottom: depth 50.5 from above (> 48), seen from below;
  //   2 (−0.5, 5, 5) beside the face x = 0: the line from either camera crosses that face (at
  //     z = 9.09 from above, z = 0.91 from below), so it is occluded.
  const std::string id = load(kCube);
  nlohmann::json above = camera({5, 5, 50}, true);
  above["perspective"]["near_mm"] = 30;
  above["perspective"]["far_mm"] = 48;
  const nlohmann::json points = {{{"weld", {5, 5, 10}}, {"approach", {5, 5, 20}}},
                                 {{"weld", {5, 5, 0}}, {"approach", {5, 5, -10}}},
                                 {{"weld", {0, 5, 5}}, {"approach", {-10, 5, 5}}}};
  nlohmann::json body = {{"view", above}, {"second_centre", {30, 5, 50}},
                         {"more_views", {{{"view", camera({5, 5, -40}, false)}}}},
                         {"points", points}, {"max_points", 2000}, {"seed", 3}};
  auto r = post("/v1/meshes/" + id + "/visible", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "cad-visible-response.schema.json"));
  auto out = nlohmann::json::parse(r.body);
  EXPECT_NEAR(out["visible_area_mm2"].get<double>(), 200, 1e-9);
  EXPECT_EQ(out["count"], 2000);
  EXPECT_EQ(out["point_visibility"], nlohmann::json({"visible", "visible", "occluded"}));
  auto store = artifacts::open_artifacts_dir(dir_);
  ASSERT_TRUE(store);
  auto ply = (*store)->get(*artifacts::ArtifactId::parse(out["cloud"].get<std::string>()));
  ASSERT_TRUE(ply);
  const std::size_t header = ply->bytes.find("end_header\n");
  ASSERT_EQ(ply->bytes.size() - header - 11, 2000u * 6 * sizeof(float));
  int bottom = 0;
  for (std::size_t i = 0; i < 2000; ++i) {
    float v[6];
    std::memcpy(v, ply->bytes.data() + header + 11 + i * sizeof v, sizeof v);
    ASSERT_TRUE(std::abs(v[2] - 10) < 1e-4 || std::abs(v[2]) < 1e-4) << v[2];  // the top or the bottom
    bottom += std::abs(v[2]) < 1e-4;
  }
  EXPECT_NEAR(bottom, 1000, 5 * std::sqrt(2000 * 0.25));  // half each: Binomial(2000, 1/2)

  // The first view alone: the top only; the point under the bottom is out of its depth range.
  body.erase("more_views");
  r = post("/v1/meshes/" + id + "/visible", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  out = nlohmann::json::parse(r.body);
  EXPECT_NEAR(out["visible_area_mm2"].get<double>(), 100, 1e-9);
  EXPECT_EQ(out["point_visibility"], nlohmann::json({"visible", "out_of_range", "occluded"}));
  body.erase("points");
  out = nlohmann::json::parse(post("/v1/meshes/" + id + "/visible", body.dump()).body);
  EXPECT_FALSE(out.contains("point_visibility"));  // only when asked
}

// Issue 15: surface seen more obliquely than max_incidence_deg is not visible. Looking along
// (1, 0, −1)/√2 the cube shows its top and its −x face, each at 45°: both kept at a 50° limit
// (200 mm² in all), neither at 40°; beyond 90° the member is refused.
TEST_F(CadContract, VisibleSurfaceLeavesOutWhatIsSeenAtGrazingIncidence) {
  const std::string id = load(kCube);
  const nlohmann::json oblique = {{"orthographic", {{"direction", {1, 0, -1}}, {"width", 64}, {"height", 64}}}};
  auto r = post("/v1/meshes/" + id + "/visible",
                nlohmann::json{{"view", oblique}, {"max_points", 400}, {"max_incidence_deg", 50}}.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_NEAR(nlohmann::json::parse(r.body)["visible_area_mm2"].get<double>(), 200, 20);
  r = post("/v1/meshes/" + id + "/visible", nlohmann::json{{"view", oblique}, {"max_incidence_deg", 40}}.dump());
  EXPECT_TRUE(is_problem(r, 422)) << r.status << " " << r.body;
  r = post("/v1/meshes/" + id + "/visible", nlohmann::json{{"view", oblique}, {"max_incidence_deg", 91}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/max_incidence_deg");
}

TEST_F(CadContract, VisibleRequestErrorsPointAtTheirMember) {
  const std::string id = load(kCube);
  auto pointer_of = [&](const nlohmann::json& body) {
    auto r = post("/v1/meshes/" + id + "/visible", body.dump());
    EXPECT_TRUE(is_problem(r, 422)) << r.status << " " << r.body;
    const auto j = nlohmann::json::parse(r.body, nullptr, false);
    return j.contains("errors") ? j["errors"][0].value("pointer", std::string("?")) : std::string("none");
  };
  const nlohmann::json top = {{"orthographic", {{"direction", {0, 0, -1}}}}};
  nlohmann::json no_size = camera({5, 5, 50}, true);
  no_size["perspective"].erase("width");
  EXPECT_EQ(pointer_of({{"view", top}, {"more_views", {{{"view", top}}, {{"view", no_size}}}}}), "/more_views/1/view/perspective");
  nlohmann::json inverted = camera({5, 5, 50}, true);
  inverted["perspective"]["near_mm"] = 60, inverted["perspective"]["far_mm"] = 50;
  EXPECT_EQ(pointer_of({{"view", top}, {"more_views", {{{"view", inverted}}}}}), "/more_views/0/view/perspective/far_mm");
  EXPECT_EQ(pointer_of({{"view", top}, {"points", {{{"weld", {5, 5, 10}}, {"approach", {5, 5, 20}}},
                                                   {{"weld", {5, 5, 10}}, {"approach", {5, 5, 10}}}}}}),
            "/points/1/approach");
  // Limits: 63 more views (a job's 64 scans), 10,000 points (the schema's maxItems).
  nlohmann::json too_many = nlohmann::json::array();
  for (int k = 0; k < 64; ++k) too_many.push_back({{"view", top}});
  EXPECT_EQ(pointer_of({{"view", top}, {"more_views", too_many}}), "/more_views");
  nlohmann::json most = too_many;
  most.erase(most.begin());
  EXPECT_EQ(post("/v1/meshes/" + id + "/visible", nlohmann::json{{"view", top}, {"more_views", most}, {"max_points", 10}}.dump()).status, 200u);
  nlohmann::json many = nlohmann::json::array();
  for (int k = 0; k < 10001; ++k) many.push_back({{"weld", {5, 5, 10}}, {"approach", {5, 5, 20}}});
  EXPECT_EQ(pointer_of({{"view", top}, {"points", many}}), "/points");
}

TEST_F(CadContract, BadMeshesAndUnknownIdsAreProblems) {
  EXPECT_TRUE(is_problem(post("/v1/meshes", "", "model/stl"), 400));
  EXPECT_TRUE(is_problem(post("/v1/meshes", "solid x\n facet normal 0 0 0\n  outer loop\n   vertex 0 0", "model/stl"), 422));
  EXPECT_TRUE(is_problem(post("/v1/meshes", std::string(200, '\x07'), "model/stl"), 422));
  EXPECT_TRUE(is_problem(post("/v1/meshes", "solid empty\nendsolid empty\n", "model/stl"), 422));  // no triangles
  std::string nan_cube = kCube;
  nan_cube.replace(nan_cube.find("vertex ") + 7, 8, "nan");
  EXPECT_TRUE(is_problem(post("/v1/meshes", nan_cube, "model/stl"), 422));
  EXPECT_TRUE(is_problem(post("/v1/meshes?units=furlong", kCube, "model/stl"), 400));
  EXPECT_TRUE(is_problem(post("/v1/meshes?format=dwg", kCube, "model/stl"), 415));
  EXPECT_TRUE(is_problem(post("/v1/meshes", R"({"artifact": "sha256:nothex"})"), 422));
  auto unknown = client_for(*service_).request(http::Method::get, "/v1/meshes/" + std::string(64, 'a') + "-mm");
  ASSERT_TRUE(unknown);
  EXPECT_TRUE(is_problem(*unknown, 404));
  auto garbage_id = client_for(*service_).request(http::Method::get, "/v1/meshes/not-a-mesh");
  ASSERT_TRUE(garbage_id);
  EXPECT_TRUE(is_problem(*garbage_id, 404));
  EXPECT_TRUE(is_problem(post("/v1/meshes/" + std::string(64, 'a') + "-mm/pick", nlohmann::json{{"rays", {ray({0, 0, 1}, {0, 0, -1})}}}.dump()), 404));
}

TEST_F(CadContract, MeshOverTheTriangleLimitIs413) {
  start({"--max-triangles", "12"});
  EXPECT_EQ(post("/v1/meshes", kCube, "model/stl").status, 201u);
  EXPECT_TRUE(is_problem(post("/v1/meshes", kCubeTower, "model/stl"), 413));
}

}  // namespace
}  // namespace seampath::contract
