// Contract of the orchestrator's HMI routes (issue 8): the bundle's static files at / and
// /assets/{file} (content types, revalidation, open without a token, no way out of --hmi-dir),
// and the /v1/hmi/meshes… proxy to the cad service (responses as cad gives them, against
// proto-json; errors as problems, a cad service that is down as a 502).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "service_test.hpp"
#include "seampath/artifacts/sha256.hpp"

namespace seampath::contract {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

// A 10 mm cube with a 1×1×20 tower at its corner, so the bounding-box top (z = 20) lies above
// the cube's top (z = 10): p1 and p2 of a vertical pick differ.
std::string cube_tower_stl() {
  auto facets = [](std::array<double, 3> lo, std::array<double, 3> hi) {
    const double v[8][3] = {{lo[0], lo[1], lo[2]}, {hi[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]}, {lo[0], hi[1], lo[2]},
                            {lo[0], lo[1], hi[2]}, {hi[0], lo[1], hi[2]}, {hi[0], hi[1], hi[2]}, {lo[0], hi[1], hi[2]}};
    const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    std::string out;
    for (const auto& t : f) {
      out += "facet normal 0 0 0\nouter loop\n";
      for (int k : t) out += "vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
      out += "endloop\nendfacet\n";
    }
    return out;
  };
  return "solid t\n" + facets({0, 0, 0}, {10, 10, 10}) + facets({0, 0, 10}, {1, 1, 20}) + "endsolid t\n";
}

class OrchestratorHmi : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("seampath-contract-hmi-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    write(root_ / "secret.txt", kSecret);  // beside the bundle: must never be served
    write(root_ / "dist/index.html", "<!doctype html><title>seampath</title>");
    write(root_ / "dist/assets/app.js", "console.log('hmi');");
    write(root_ / "dist/assets/app.css", "body{}");
    write(root_ / "dist/assets/app.js.map", "{}");
    write(root_ / "dist/assets/.hidden", kSecret);
    fs::create_symlink(root_ / "secret.txt", root_ / "dist/assets/link.js");
    cad_ = std::make_unique<ServiceProcess>(service_binary("cad"),
                                            std::vector<std::string>{"--artifacts-dir", (root_ / "cad").string(), "--access-log", "false"});
    start({});
  }
  void TearDown() override {
    orch_.reset();
    cad_.reset();
    fs::remove_all(root_);
  }
  void start(std::vector<std::string> extra) {
    orch_.reset();
    std::vector<std::string> args = {"--data-dir", (root_ / "data").string(), "--access-log", "false",
                                     "--cad-url", cad_->url()};
    if (std::find(extra.begin(), extra.end(), "--hmi-dir") == extra.end()) {
      args.insert(args.end(), {"--hmi-dir", (root_ / "dist").string()});
    }
    args.insert(args.end(), extra.begin(), extra.end());
    orch_ = std::make_unique<ServiceProcess>(service_binary("orchestrator"), args);
  }
  http::ClientResponse call(http::Method m, const std::string& target, const std::string& body = {},
                            const std::string& type = "application/json", http::Headers h = {}) {
    if (!body.empty()) h.set("content-type", type);
    auto r = client_for(*orch_).request(m, target, body, h);
    EXPECT_TRUE(r) << r.error();
    return r ? *r : http::ClientResponse{};
  }
  // A mesh the cad service knows (stored in its own artifact dir), loaded through the proxy.
  std::string load_cube_tower() {
    const std::string stl = cube_tower_stl();
    auto stored = client_for(*cad_).request(http::Method::post, "/v1/meshes", stl, [] {
      http::Headers h;
      h.set("content-type", "model/stl");
      return h;
    }());
    EXPECT_TRUE(stored && stored->status == 201);
    auto r = call(http::Method::post, "/v1/hmi/meshes",
                  nlohmann::json{{"artifact", "sha256:" + artifacts::sha256_hex(stl)}, {"units", "mm"}, {"format", "stl"}}.dump());
    EXPECT_EQ(r.status, 201u) << r.body;
    EXPECT_TRUE(matches_schema(r.body, "cad-mesh-summary.schema.json"));
    const std::string id = nlohmann::json::parse(r.body, nullptr, false).value("mesh_id", "");
    EXPECT_EQ(r.headers.get("location"), "/v1/hmi/meshes/" + id);
    return id;
  }

  static constexpr const char* kSecret = "TOP-SECRET-NOT-IN-THE-BUNDLE";
  fs::path root_;
  std::unique_ptr<ServiceProcess> cad_, orch_;
};

TEST_F(OrchestratorHmi, ServesTheBundleWithContentTypesAndRevalidation) {
  for (const std::string target : {"/", "/index.html"}) {
    auto r = call(http::Method::get, target);
    EXPECT_EQ(r.status, 200u) << target;
    EXPECT_EQ(r.body, "<!doctype html><title>seampath</title>");
    EXPECT_EQ(r.headers.get("content-type"), "text/html; charset=utf-8");
    EXPECT_TRUE(r.headers.get("content-security-policy").value_or("").starts_with("default-src 'self'"));
    EXPECT_EQ(r.headers.get("x-content-type-options"), "nosniff");
  }
  auto js = call(http::Method::get, "/assets/app.js");
  EXPECT_EQ(js.status, 200u);
  EXPECT_EQ(js.body, "console.log('hmi');");
  EXPECT_EQ(js.headers.get("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(js.headers.get("cache-control"), "no-cache");  // a rebuilt bundle keeps its names
  EXPECT_EQ(call(http::Method::get, "/assets/app.css").headers.get("content-type"), "text/css; charset=utf-8");
  EXPECT_EQ(call(http::Method::get, "/assets/app.js.map").headers.get("content-type"), "application/json");

  const std::string etag(js.headers.get("etag").value_or(""));
  ASSERT_FALSE(etag.empty());
  http::Headers inm;
  inm.set("if-none-match", etag);
  auto again = call(http::Method::get, "/assets/app.js", {}, {}, inm);
  EXPECT_EQ(again.status, 304u);
  EXPECT_TRUE(again.body.empty());
  auto head = call(http::Method::head, "/assets/app.js");
  EXPECT_EQ(head.status, 200u);
  EXPECT_TRUE(head.body.empty());

  EXPECT_TRUE(is_problem(call(http::Method::get, "/assets/missing.js"), 404));
  EXPECT_TRUE(is_problem(call(http::Method::post, "/", "x", "text/plain"), 405));
}

TEST_F(OrchestratorHmi, NothingOutsideTheBundleIsReachable) {
  // Raw request lines, so no client normalises the dots away first.
  for (const std::string target :
       {"/assets/../secret.txt", "/assets/%2e%2e/secret.txt", "/assets/..%2fsecret.txt", "/assets/%2e%2e%2fsecret.txt",
        "/assets/%2E%2E%2F%2E%2E%2Fsecret.txt", "/assets/..%5csecret.txt", "/assets/..", "/assets/%2e%2e",
        "/assets/.hidden", "/assets/link.js", "/assets/app.js%00.png", "/../secret.txt", "/%2e%2e/secret.txt",
        "/assets//../../secret.txt", "/assets/~/secret.txt", "/secret.txt"}) {
    const std::string raw = raw_exchange(orch_->port(), "GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", true);
    const RawResponse r = parse_raw(raw);
    EXPECT_TRUE(r.status == 404 || r.status == 400) << target << " → " << r.status;
    EXPECT_EQ(raw.find(kSecret), std::string::npos) << target << " leaked the file beside the bundle";
  }
}

TEST_F(OrchestratorHmi, StaticFilesAreOpenButTheProxyNeedsAToken) {
  start({"--tokens", "s3cret"});
  EXPECT_EQ(call(http::Method::get, "/").status, 200u);  // the sign-in page itself
  EXPECT_EQ(call(http::Method::get, "/assets/app.js").status, 200u);
  auto denied = call(http::Method::post, "/v1/hmi/meshes", R"({"artifact":"sha256:00"})");
  EXPECT_TRUE(is_problem(denied, 401));
  http::Headers auth;
  auth.set("authorization", "Bearer s3cret");
  // With the token the request reaches cad, which judges the body (a malformed id: 422).
  EXPECT_EQ(call(http::Method::post, "/v1/hmi/meshes", R"({"artifact":"sha256:00"})", "application/json", auth).status, 422u);
}

TEST_F(OrchestratorHmi, OnlyOperatorsSetUpMeshes) {
  write(root_ / "tokens", "op-token operator\nview-token viewer\n");
  start({"--tokens-file", (root_ / "tokens").string()});
  http::Headers auth;
  auth.set("authorization", "Bearer view-token");
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/hmi/meshes", R"({"artifact":"sha256:00"})", "application/json", auth), 403));
  EXPECT_EQ(call(http::Method::get, "/").status, 200u);
  auth.set("authorization", "Bearer op-token");
  EXPECT_EQ(call(http::Method::post, "/v1/hmi/meshes", R"({"artifact":"sha256:00"})", "application/json", auth).status, 422u);
}

TEST_F(OrchestratorHmi, WithoutAnHmiDirThereIsNoPage) {
  start({"--hmi-dir", ""});
  EXPECT_TRUE(is_problem(call(http::Method::get, "/"), 404));
  EXPECT_TRUE(is_problem(call(http::Method::get, "/assets/app.js"), 404));
}

TEST_F(OrchestratorHmi, ProxiesMeshLoadingPickingAndPathFrames) {
  const std::string id = load_cube_tower();
  ASSERT_FALSE(id.empty());
  auto summary = call(http::Method::get, "/v1/hmi/meshes/" + id);
  EXPECT_EQ(summary.status, 200u);
  EXPECT_TRUE(matches_schema(summary.body, "cad-mesh-summary.schema.json"));

  const nlohmann::json rays = {{{"origin", {5, 5, 100}}, {"direction", {0, 0, -1}}},
                               {{"origin", {8, 5, 100}}, {"direction", {0, 0, -1}}},
                               {{"origin", {50, 50, 100}}, {"direction", {0, 0, -1}}}};
  auto pick = call(http::Method::post, "/v1/hmi/meshes/" + id + "/pick", nlohmann::json{{"rays", rays}}.dump());
  ASSERT_EQ(pick.status, 200u) << pick.body;
  EXPECT_TRUE(matches_schema(pick.body, "cad-pick-response.schema.json"));
  auto hits = nlohmann::json::parse(pick.body)["hits"];
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_EQ(hits[0]["p1"], nlohmann::json({5.0, 5.0, 30.0}));  // bounding-box top (z = 20) grown by the 10 mm clearance
  EXPECT_EQ(hits[0]["p2"], nlohmann::json({5.0, 5.0, 10.0}));  // the cube's top face
  EXPECT_FALSE(hits[2]["hit"].get<bool>());

  const nlohmann::json two = {rays[0], rays[1]};
  auto path = call(http::Method::post, "/v1/hmi/meshes/" + id + "/path", nlohmann::json{{"rays", two}}.dump());
  ASSERT_EQ(path.status, 200u) << path.body;
  EXPECT_TRUE(matches_schema(path.body, "cad-path-response.schema.json"));
  auto cps = nlohmann::json::parse(path.body)["control_points"];
  ASSERT_EQ(cps.size(), 2u);
  EXPECT_EQ(cps[0]["weld"]["position"], nlohmann::json({5.0, 5.0, 10.0}));
  // Tool frame x along u = p2 − p1 (straight down): the matrix's first column.
  const auto& m = cps[0]["weld"]["matrix"];
  EXPECT_NEAR(m[2][0].get<double>(), -1.0, 1e-12);
}

TEST_F(OrchestratorHmi, ProxyErrorsAreProblems) {
  const std::string id = load_cube_tower();
  // cad's own validation comes through unchanged: 422 with the pointer of the bad field.
  auto bad = call(http::Method::post, "/v1/hmi/meshes/" + id + "/pick", R"({"rays":[{"origin":[0,0]}]})");
  EXPECT_TRUE(is_problem(bad, 422));
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/hmi/meshes/" + id + "/pick", "{", "application/json"), 400));
  // Only JSON is forwarded: files go to /v1/artifacts first.
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/hmi/meshes", "solid x", "model/stl"), 415));
  // A mesh id outside the cad service's alphabet never reaches it; an unknown one is cad's 404.
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/hmi/meshes/a.b%3Fx/pick", R"({"rays":[]})"), 404));
  EXPECT_TRUE(is_problem(call(http::Method::get, "/v1/hmi/meshes/" + std::string(64, 'a') + "-mm"), 404));

  cad_->stop();  // the cad service down: a 502 that says which service and where
  auto down = call(http::Method::post, "/v1/hmi/meshes/" + id + "/pick",
                   R"({"rays":[{"origin":[5,5,100],"direction":[0,0,-1]}]})");
  EXPECT_TRUE(is_problem(down, 502));
  EXPECT_NE(nlohmann::json::parse(down.body).value("detail", "").find("CAD service"), std::string::npos) << down.body;
}

}  // namespace
}  // namespace seampath::contract
