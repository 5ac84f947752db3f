// Contract of the scan service's decode, cloud and simulate routes (issue 4) and their input
// checks; responses validated against proto-json. The merge route: scan_merge_test.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "scan_fixture.hpp"
#include "seampath/scan/simulator.hpp"

namespace seampath::contract {
namespace {

TEST_F(ScanContract, XyzCloudInMetresIsPlacedInTheBaseFrameWithNaNsCounted) {
  // A 5×5 grid on the plane z = 0 (metres), one NaN line; pose shifts it by +100 mm in x.
  std::string xyz;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) xyz += std::to_string(0.01 * i) + " " + std::to_string(0.01 * j) + " 0\n";
  xyz += "nan 0 0\n";
  const std::string id = store(xyz, "text/plain");
  nlohmann::json body = {{"cloud", id}, {"format", "xyz"}, {"units", "m"},
                         {"pose", {{"position", {100, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}}};
  auto r = post("/v1/scans/cloud", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-result.schema.json"));
  auto out = nlohmann::json::parse(r.body);
  EXPECT_EQ(out["points"], 25);
  EXPECT_EQ(out["report"]["dropped_non_finite"], 1);
  EXPECT_FALSE(out.contains("mesh"));  // XYZ has no grid to triangulate
  EXPECT_EQ(out["report"]["mesh_reason"], "unorganised cloud");
  const std::string ply = read_back(out["cloud"]);
  const std::size_t header = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size() - header, 25u * 6 * sizeof(float));
  for (std::size_t i = 0; i < 25; ++i) {
    float v[6];
    std::memcpy(v, ply.data() + header + i * sizeof v, sizeof v);
    EXPECT_GE(v[0], 100.0f - 1e-3f);
    EXPECT_LE(v[0], 140.0f + 1e-3f);  // 0..40 mm + 100 mm
    EXPECT_NEAR(v[2], 0.0f, 1e-4);
    EXPECT_NEAR(std::abs(v[5]), 1.0f, 1e-4);  // the plane's normal is ±z
  }
}

// An organised PCD in metres, 6 × 4 points 2 mm apart seen from its sensor at the origin along
// +z: a plane at 200 mm (columns 0–2), a 5 mm step up to 205 mm (columns 3–5), a NaN at row 2,
// column 4. `height` 1 writes the same points as an unorganised cloud.
std::string stepped_pcd(int width, int height) {
  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(width) +
                    "\nHEIGHT " + std::to_string(height) + "\nPOINTS 24\nDATA ascii\n";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 6; ++c) {
      pcd += r == 2 && c == 4 ? std::string("nan nan nan\n")
                              : std::to_string(0.002 * c) + " " + std::to_string(0.002 * r) + " " + (c < 3 ? "0.2\n" : "0.205\n");
    }
  }
  return pcd;
}

// encode_ply(TriangleMesh): float32 x y z per vertex, then per face a uchar 3 and three int32.
struct PlyMesh {
  std::vector<geom::Vec3> vertices;
  std::vector<std::array<std::int32_t, 3>> faces;
};
PlyMesh read_ply_mesh(const std::string& ply) {
  const std::size_t nv = std::stoul(ply.substr(ply.find("element vertex ") + 15));
  const std::size_t nf = std::stoul(ply.substr(ply.find("element face ") + 13));
  std::size_t at = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.size() - at, nv * 12 + nf * 13);
  PlyMesh m;
  for (std::size_t i = 0; i < nv; ++i, at += 12) {
    float v[3];
    std::memcpy(v, ply.data() + at, sizeof v);
    m.vertices.emplace_back(v[0], v[1], v[2]);
  }
  for (std::size_t i = 0; i < nf; ++i, at += 13) {
    EXPECT_EQ(ply[at], 3);
    std::memcpy(m.faces.emplace_back().data(), ply.data() + at + 1, 12);
  }
  return m;
}

TEST_F(ScanContract, OrganisedPcdGivesAMeshThatDoesNotBridgeTheStep) {
  // Rotated 90° about x and moved +100 mm in x: the sensor lands at (100, 0, 0) and base y = −z.
  const nlohmann::json pose = {{"position", {100, 0, 0}}, {"quaternion", {std::sqrt(0.5), std::sqrt(0.5), 0, 0}}};
  auto r = post("/v1/scans/cloud", nlohmann::json{{"cloud", store(stepped_pcd(6, 4), "text/plain")}, {"format", "pcd"},
                                                  {"units", "m"}, {"pose", pose}}.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-result.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  EXPECT_EQ(out["points"], 23);
  EXPECT_EQ(out["report"]["dropped_non_finite"], 1);
  EXPECT_FALSE(out["report"].contains("mesh_reason"));
  ASSERT_TRUE(out.contains("mesh"));
  // 15 cells of 2 triangles: the 3 across the step give none (5 mm > the 2 mm limit, in mm after
  // the unit scaling), the 4 around the NaN give 1 + 0 + 0 + 1; 8 × 2 + 2 = 18.
  EXPECT_EQ(out["report"]["mesh_triangles"], 18);
  const PlyMesh mesh = read_ply_mesh(read_back(out["mesh"]));
  ASSERT_EQ(mesh.faces.size(), 18u);
  // The mesh's vertices are the cloud's points, in the base frame.
  const auto cloud = ply_float_rows(read_back(out["cloud"]), 6);
  ASSERT_EQ(mesh.vertices.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(mesh.vertices[i], geom::Vec3(cloud[i][0], cloud[i][1], cloud[i][2])) << i;
  }
  const geom::Vec3 sensor(100, 0, 0);
  for (const auto& f : mesh.faces) {
    ASSERT_TRUE(std::all_of(f.begin(), f.end(), [&](std::int32_t i) { return i >= 0 && std::size_t(i) < cloud.size(); }));
    const geom::Vec3 &a = mesh.vertices[std::size_t(f[0])], &b = mesh.vertices[std::size_t(f[1])], &c = mesh.vertices[std::size_t(f[2])];
    EXPECT_LT(std::abs(a.y() - b.y()) + std::abs(a.y() - c.y()), 1.0);  // one side of the step
    EXPECT_GT((b - a).cross(c - a).dot(sensor - a), 0);                  // wound towards the sensor
  }

  // The same points without their grid: no mesh, and the response says why.
  r = post("/v1/scans/cloud", nlohmann::json{{"cloud", store(stepped_pcd(24, 1), "text/plain")}, {"format", "pcd"},
                                             {"units", "m"}}.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-result.schema.json"));
  const auto flat = nlohmann::json::parse(r.body);
  EXPECT_EQ(flat["points"], 23);
  EXPECT_FALSE(flat.contains("mesh"));
  EXPECT_EQ(flat["report"]["mesh_reason"], "unorganised cloud");
}

TEST_F(ScanContract, CloudErrorsAreProblems) {
  EXPECT_TRUE(is_problem(post("/v1/scans/cloud", nlohmann::json{{"cloud", store("nan nan nan\n", "text/plain")}, {"format", "xyz"}}.dump()), 422));
  auto missing = post("/v1/scans/cloud", nlohmann::json{{"cloud", "sha256:" + std::string(64, 'e')}}.dump());
  ASSERT_TRUE(is_problem(missing, 404));
  EXPECT_EQ(nlohmann::json::parse(missing.body)["errors"][0]["pointer"], "/cloud");
  EXPECT_TRUE(is_problem(post("/v1/scans/cloud", R"({"cloud": 5})"), 422));
  EXPECT_TRUE(is_problem(post("/v1/scans/cloud", R"({"cloud": )"), 400));
  EXPECT_TRUE(is_problem(post("/v1/scans/cloud", "{}", "text/plain"), 415));
}

TEST_F(ScanContract, SimulatedPlaneDecodesToThatPlaneInTheBaseFrame) {
  // The core's simulator renders the plane x = 0 (depth 400 mm) as the scanner sees it, all 61
  // stripes of [10, 70] on the image (the decoder indexes by the pattern's ends); the image
  // travels as a PNG artifact; the robot pose moves S by +1000 mm in z, so base z = S z + 1000.
  const auto c = calibration();
  const std::string id = store(simulated_plane_png(2), "image/png");
  nlohmann::json robot = {{"position", {0, 0, 1000}}, {"quaternion", {1, 0, 0, 0}}};
  auto r = post("/v1/scans/decode", nlohmann::json{{"image", id}, {"calibration", c}, {"robot_pose", robot},
                                                   {"hand_eye", kIdentity}}.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "scan-result.schema.json"));
  auto out = nlohmann::json::parse(r.body);
  EXPECT_GT(out["points"].get<int>(), 10000);
  EXPECT_GT(out["report"]["stripes_found"].get<int>(), 20);
  EXPECT_GT(out["report"]["mesh_triangles"].get<int>(), 10000);
  // Each point carries its stripe index and pixel (issue 4 point 2): the header declares them, and
  // eq. 7 (DESIGN.md §4) from (row, col, stripe), moved by the robot pose, gives the point back.
  const std::string ply = read_back(out["cloud"]);
  ASSERT_NE(ply.find(kDecodedPlyProperties), std::string::npos) << ply.substr(0, 400);
  const auto vertices = decoded_vertices(ply);
  const std::size_t n = vertices.size();
  ASSERT_EQ(n, out["points"].get<std::size_t>());
  const double Ds = c["Ds"], Dp = c["Dp"], W = c["W"], P = c["P"], v0 = c["v0"], h0 = c["h0"];
  double sum_abs_x = 0, sum_normal_x = 0, worst_eq7 = 0;
  for (const DecodedVertex& v : vertices) {
    sum_abs_x += std::abs(v.p[0]);
    EXPECT_LT(std::abs(v.p[0]), 0.5f);  // on the plane x = 0
    EXPECT_GT(std::abs(v.n[0]), 0.98f);  // normal ±x within 11° at noise σ = 2
    sum_normal_x += std::abs(v.n[0]);
    ASSERT_GE(v.stripe, c["n_min"].get<int>());
    ASSERT_LE(v.stripe, c["n_max"].get<int>());
    ASSERT_GE(v.col, 0);
    ASSERT_LT(v.col, c["width"].get<int>());
    ASSERT_GE(v.row, 0.0f);
    ASSERT_LE(v.row, c["height"].get<float>() - 1);
    const double den = (v.row - v0) * P * Dp + W * v.stripe;
    const geom::Vec3 eq7(Dp - Dp * Ds / den, (v.col - h0) * P * Dp * Ds / den, W * v.stripe * Ds / den + 1000.0);
    worst_eq7 = std::max(worst_eq7, (eq7 - geom::Vec3(v.p[0], v.p[1], v.p[2])).norm());
  }
  EXPECT_LT(worst_eq7, 1e-3);  // float32 storage of row and coordinates
  EXPECT_LT(sum_abs_x / n, 0.05);  // mean error < 0.05 mm (issue 4)
  EXPECT_GT(sum_normal_x / n, 0.999);
  // The scanned mesh carries each point's grid normal after its coordinates (online picking on
  // the points fits planes from them): the cloud's points and normals, vertex for vertex.
  const std::string mesh = read_back(out["mesh"]);
  ASSERT_NE(mesh.find("property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face"),
            std::string::npos) << mesh.substr(0, 300);
  ASSERT_EQ(std::stoul(mesh.substr(mesh.find("element vertex ") + 15)), n);
  std::size_t at = mesh.find("end_header\n") + 11;
  for (std::size_t i = 0; i < n; ++i, at += 24) {
    float v[6];
    std::memcpy(v, mesh.data() + at, sizeof v);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(v[k], vertices[i].p[k]) << i;
      ASSERT_EQ(v[3 + k], vertices[i].n[k]) << i;
    }
  }
}

TEST_F(ScanContract, SimulateThenDecodeRecoversThePlane) {
  // A 600×600 mm square facing the scanner at x = −20 (depth 420 mm), as an ASCII STL; the scan
  // service renders it, then decodes its own image: every point on x = −20.
  const std::string stl =
      "solid q\n facet normal 1 0 0\n  outer loop\n   vertex -20 -300 -300\n   vertex -20 300 -300\n"
      "   vertex -20 300 300\n  endloop\n endfacet\n facet normal 1 0 0\n  outer loop\n   vertex -20 -300 -300\n"
      "   vertex -20 300 300\n   vertex -20 -300 300\n  endloop\n endfacet\nendsolid q\n";
  const std::string mesh = store(stl, "model/stl");
  auto sim = post("/v1/scans/simulate", nlohmann::json{{"mesh", mesh}, {"calibration", calibration()}, {"robot_pose", kIdentity},
                                                       {"hand_eye", kIdentity}, {"options", {{"noise_sigma", 2}, {"seed", 3}}}}.dump());
  ASSERT_EQ(sim.status, 200u) << sim.body;
  EXPECT_TRUE(matches_schema(sim.body, "scan-simulate-response.schema.json"));
  const auto images = nlohmann::json::parse(sim.body);
  EXPECT_GT(images["lit_pixels"].get<int>(), 1000000);  // the square fills the 1280×1024 image
  auto r = post("/v1/scans/decode", nlohmann::json{{"image", images["image"]}, {"calibration", calibration()},
                                                   {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  const auto out = nlohmann::json::parse(r.body);
  EXPECT_GT(out["points"].get<int>(), 10000);
  const auto vertices = decoded_vertices(read_back(out["cloud"]));
  ASSERT_EQ(vertices.size(), out["points"].get<std::size_t>());
  double sum = 0;
  for (const DecodedVertex& v : vertices) sum += std::abs(v.p[0] + 20.0f);
  EXPECT_LT(sum / static_cast<double>(vertices.size()), 0.05);

  EXPECT_TRUE(is_problem(post("/v1/scans/simulate", nlohmann::json{{"mesh", store("garbage", "model/stl")}, {"calibration", calibration()},
                                                                  {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump()), 422));
  EXPECT_TRUE(is_problem(post("/v1/scans/simulate", nlohmann::json{{"mesh", "sha256:" + std::string(64, 'd')}, {"calibration", calibration()},
                                                                  {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump()), 404));
}

TEST_F(ScanContract, AllDarkImageHasNoStripes) {
  cv::Mat dark(1024, 1280, CV_8UC1, cv::Scalar(12));
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", dark, png));
  auto r = post("/v1/scans/decode", nlohmann::json{{"image", store(std::string(png.begin(), png.end()), "image/png")},
                                                   {"calibration", calibration()}, {"robot_pose", kIdentity},
                                                   {"hand_eye", kIdentity}}.dump());
  EXPECT_TRUE(is_problem(r, 422));
  EXPECT_NE(r.body.find("No stripes detected"), std::string::npos) << r.body;
  cv::Mat small(100, 100, CV_8UC1, cv::Scalar(12));
  ASSERT_TRUE(cv::imencode(".png", small, png));
  r = post("/v1/scans/decode", nlohmann::json{{"image", store(std::string(png.begin(), png.end()), "image/png")},
                                              {"calibration", calibration()}, {"robot_pose", kIdentity},
                                              {"hand_eye", kIdentity}}.dump());
  EXPECT_TRUE(is_problem(r, 422));  // size differs from the calibration
}

TEST_F(ScanContract, DecodeChecksCalibrationPosesAndImageBytes) {
  const std::string garbage = store(std::string(300, '\x11'), "image/png");
  auto bad_distance = calibration();
  bad_distance["Dp"] = 0;
  auto r = post("/v1/scans/decode", nlohmann::json{{"image", garbage}, {"calibration", bad_distance},
                                                   {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/calibration/Dp");

  auto unimageable = calibration();
  unimageable["depth_range_mm"] = {10, 20};
  r = post("/v1/scans/decode", nlohmann::json{{"image", garbage}, {"calibration", unimageable},
                                              {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/calibration/depth_range_mm");

  auto tilted = kIdentity;
  tilted["quaternion"] = {0.9, 0, 0, 0};
  r = post("/v1/scans/decode", nlohmann::json{{"image", garbage}, {"calibration", calibration()},
                                              {"robot_pose", tilted}, {"hand_eye", kIdentity}}.dump());
  ASSERT_TRUE(is_problem(r, 422));
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/robot_pose/quaternion");

  r = post("/v1/scans/decode", nlohmann::json{{"image", garbage}, {"calibration", calibration()},
                                              {"robot_pose", kIdentity}, {"hand_eye", kIdentity}}.dump());
  ASSERT_TRUE(is_problem(r, 422));  // corrupted image bytes
  EXPECT_EQ(nlohmann::json::parse(r.body)["errors"][0]["pointer"], "/image");
}

}  // namespace
}  // namespace seampath::contract
