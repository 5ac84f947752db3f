// Contract of the export service (issue 6): POST /v1/programs writes one artifact per file, the
// files over HTTP are byte for byte the golden files of tests/golden/export/, responses and the
// json file validate against proto-json, and bad inputs are 4xx problems naming the field.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "seampath/artifacts/artifact_client.hpp"
#include "service_test.hpp"

namespace seampath::contract {
namespace {

class ExportContract : public ServiceTest {
 protected:
  ExportContract() : ServiceTest("export", "--artifacts-dir", {}) {}
  artifacts::Blob read_back(const std::string& id) {
    auto client = artifacts::open_artifacts_dir(dir_);
    return *(*client)->get(*artifacts::ArtifactId::parse(id));
  }
};

nlohmann::json pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"position", {p.x(), p.y(), p.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

// The golden three-point fillet seam (tests/unit/export/export_fixture.hpp) as a request body.
nlohmann::json three_point_body() {
  const double h = std::sqrt(0.5);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, h, -h);  // method x along u
  R.col(1) = Eigen::Vector3d(1, 0, 0);   // along the seam
  R.col(2) = R.col(0).cross(R.col(1));
  const Eigen::Quaterniond q(R);
  nlohmann::json points = nlohmann::json::array();
  for (double x : {100.0, 150.0, 200.0}) {
    const Eigen::Vector3d weld(x, 0, 0), out = weld - 50 * R.col(0);
    points.push_back({{"approach", pose(out, q)}, {"weld", pose(weld, q)}, {"retreat", pose(out, q)}});
  }
  nlohmann::json settings = {
      {"program", "TeeFillet"},
      {"module", "TeeFilletModule"},
      {"tool", {{"name", "tTorch"},
                {"tcp", pose({0, 12.5, 380}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 9, Eigen::Vector3d::UnitY())))},
                {"mass_kg", 2.5},
                {"cog_mm", {0, 0, 150}}}},
      {"work_object", {{"name", "wobjTable"},
                       {"frame", pose({800, -200, 650}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())))}}},
      {"speeds_mm_s", {{"approach", 150}, {"weld", 8}, {"retreat", 200}}},
      {"process", {{"arc", true}, {"seam_data", "seamTee"}, {"weld_data", "weldTee"}, {"arc_schedule", 2}}}};
  return {{"path", points}, {"formats", {"rapid", "krl", "ls", "xml", "json", "csv"}}, {"settings", settings}};
}

std::string golden(const std::string& name) {
  std::ifstream in(std::filesystem::path(SEAMPATH_SOURCE_DIR) / "tests/golden/export" / name, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string first_pointer(const http::ClientResponse& r) {
  return nlohmann::json::parse(r.body)["errors"][0]["pointer"].get<std::string>();
}

TEST_F(ExportContract, ThreePointSeamGivesTheGoldenFilesAsArtifacts) {
  auto r = post("/v1/programs", three_point_body().dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "export-programs-response.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  const std::vector<std::array<std::string, 3>> expected = {
      {"rapid", "TeeFilletModule.mod", "text/x-rapid"}, {"krl_src", "TeeFillet.src", "text/x-krl"},
      {"krl_dat", "TeeFillet.dat", "text/x-krl"},      {"ls", "TEEFILLET.LS", "text/x-fanuc-ls"},
      {"xml", "TeeFillet.xml", "application/xml"},     {"json", "TeeFillet.json", "application/json"},
      {"csv", "TeeFillet.csv", "text/csv"}};
  ASSERT_EQ(out["files"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& f = out["files"][i];
    EXPECT_EQ(f["key"], expected[i][0]);
    EXPECT_EQ(f["file_name"], expected[i][1]);
    EXPECT_EQ(f["media_type"], expected[i][2]);
    EXPECT_EQ(out["programs"][expected[i][0]], f["artifact"]);  // the job's programs map
    const artifacts::Blob blob = read_back(f["artifact"]);
    EXPECT_EQ(blob.bytes, golden(expected[i][1])) << expected[i][1];
    EXPECT_EQ(blob.media_type, expected[i][2]);
    EXPECT_EQ(f["bytes"].get<std::size_t>(), blob.bytes.size());
    if (f["key"] == "json") {
      EXPECT_TRUE(matches_schema(blob.bytes, "export-program-file.schema.json"));
    }
  }
  EXPECT_EQ(out["summary"]["control_points"], 3);
  EXPECT_EQ(out["summary"]["moves"], 5);
  EXPECT_NEAR(out["summary"]["weld_length_mm"].get<double>(), 100.0, 1e-9);
  EXPECT_NEAR(out["summary"]["weld_time_s"].get<double>(), 12.5, 1e-9);
  ASSERT_EQ(out["warnings"].size(), 1u);  // KRL marks the arc by comments
  EXPECT_NE(out["warnings"][0].get<std::string>().find("krl"), std::string::npos);
}

TEST_F(ExportContract, DefaultsNeedOnlyThePathAndTheFormats) {
  const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();  // method frame = base axes, u along +x
  nlohmann::json body = {{"path", {{{"approach", pose({-100, 0, 0}, I)}, {"weld", pose({0, 0, 0}, I)},
                                              {"retreat", pose({-100, 0, 0}, I)}}}},
                         {"formats", {"rapid", "json"}}};
  auto r = post("/v1/programs", body.dump());
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "export-programs-response.schema.json"));
  const auto out = nlohmann::json::parse(r.body);
  EXPECT_EQ(out["summary"]["moves"], 3);
  const std::string rapid = read_back(out["programs"]["rapid"]).bytes;
  EXPECT_NE(rapid.find("MODULE SeampathModule\n"), std::string::npos);
  EXPECT_NE(rapid.find("PROC SeampathWeld()"), std::string::npos);
  EXPECT_NE(rapid.find("MoveJ pApproach1, vApproach, zTransit, tSeampath \\WObj:=wobjSeampath;"), std::string::npos);
  EXPECT_NE(rapid.find("MoveL pWeld1, vApproach, fine, tSeampath \\WObj:=wobjSeampath;"), std::string::npos);
  EXPECT_EQ(rapid.find("ArcL"), std::string::npos);
  // Default remap: tool x = base y, tool y = base z, tool z = base x: 120° about (1,1,1), q = (½,½,½,½).
  EXPECT_NE(rapid.find("CONST robtarget pWeld1 := [[0.0000,0.0000,0.0000],[0.50000000,0.50000000,0.50000000,0.50000000]"),
            std::string::npos) << rapid;
  EXPECT_TRUE(matches_schema(read_back(out["programs"]["json"]).bytes, "export-program-file.schema.json"));
}

TEST_F(ExportContract, InvalidInputsAre422NamingTheField) {
  auto expect_422 = [&](nlohmann::json body, const std::string& pointer) {
    auto r = post("/v1/programs", body.dump());
    ASSERT_TRUE(is_problem(r, 422)) << pointer;
    EXPECT_EQ(first_pointer(r), pointer) << r.body;
  };
  auto body = three_point_body();
  body["path"][1]["weld"]["quaternion"] = {1, 0, 0, 0.01};
  expect_422(body, "/path/1/weld/quaternion");
  body = three_point_body();
  body["path"][1]["weld"] = body["path"][0]["weld"];
  expect_422(body, "/path/1/weld");
  body = three_point_body();
  body["settings"]["program"] = "2ndSeam";
  expect_422(body, "/settings/program");
  body = three_point_body();
  body["settings"]["tool"]["name"] = "MODULE";
  expect_422(body, "/settings/tool/name");
  body = three_point_body();
  body["settings"]["tool_axes"] = {{"x", "+x"}, {"z", "-x"}};
  expect_422(body, "/settings/tool_axes/z");
  body = three_point_body();
  body["settings"]["work_object"]["frame"]["position"] = {0, 0, "far"};
  expect_422(body, "/settings/work_object/frame/position/2");
  body = three_point_body();
  body["formats"] = {"rapid", "gcode"};
  expect_422(body, "/formats/1");
  body = three_point_body();
  body["formats"] = {"xml", "xml"};
  expect_422(body, "/formats/1");
  body = three_point_body();
  body["path"] = {body["path"][0]};  // an arc needs a start and an end
  expect_422(body, "/path");
  body = three_point_body();
  body["settings"]["speeds_mm_s"]["weld"] = 0;
  expect_422(body, "/settings/speeds_mm_s/weld");
  body = three_point_body();
  body.erase("path");
  expect_422(body, "/path");
}

TEST_F(ExportContract, TransportErrorsAreProblems) {
  EXPECT_TRUE(is_problem(post("/v1/programs", R"({"path": )"), 400));
  EXPECT_TRUE(is_problem(post("/v1/programs", three_point_body().dump(), "text/plain"), 415));
  EXPECT_TRUE(is_problem(get("/v1/programs"), 405));
}

}  // namespace
}  // namespace seampath::contract
