// Contract of the orchestrator's artifact store (DESIGN.md §5, issue 2 point 8) and the error
// cases of point 5 on its routes: over-limit, truncated and stalled bodies, wrong Content-Type,
// invalid JSON, schema violations, bearer tokens.
#include <filesystem>

#include "service_test.hpp"
#include "seampath/artifacts/sha256.hpp"

namespace seampath::contract {
namespace {

class OrchestratorArtifacts : public ServiceTest {
 protected:
  OrchestratorArtifacts()
      : ServiceTest("orchestrator", "--data-dir", {"--max-artifact-bytes", "4096", "--read-timeout-ms", "1000"}) {}
};

TEST_F(OrchestratorArtifacts, UploadIsAddressedBySha256OfItsBytes) {
  auto r = post("/v1/artifacts", "solid", "model/stl");
  ASSERT_EQ(r.status, 201u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "artifact.schema.json"));
  auto body = nlohmann::json::parse(r.body);
  EXPECT_EQ(body["id"], "sha256:" + artifacts::sha256_hex("solid"));
  EXPECT_EQ(body["size"], 5);
  EXPECT_EQ(body["media_type"], "model/stl");
  EXPECT_EQ(r.headers.get("location"), "/v1/artifacts/" + body["id"].get<std::string>());
  // The same bytes give the same id.
  EXPECT_EQ(nlohmann::json::parse(post("/v1/artifacts", "solid", "text/plain").body)["id"], body["id"]);
}

TEST_F(OrchestratorArtifacts, GetReturnsTheBytesWithEtagRangesAndHead) {
  const std::string bytes = "0123456789";
  const std::string id = nlohmann::json::parse(post("/v1/artifacts", bytes, "text/plain").body)["id"];
  auto full = get("/v1/artifacts/" + id);
  EXPECT_EQ(full.status, 200u);
  EXPECT_EQ(full.body, bytes);
  EXPECT_EQ(full.headers.get("content-type"), "text/plain");
  const std::string etag = "\"" + id.substr(7) + "\"";
  EXPECT_EQ(full.headers.get("etag"), etag);

  http::Headers inm;
  inm.set("if-none-match", etag);
  EXPECT_EQ(get("/v1/artifacts/" + id, inm).status, 304u);

  http::Headers range;
  range.set("range", "bytes=2-4");
  auto part = get("/v1/artifacts/" + id, range);
  EXPECT_EQ(part.status, 206u);
  EXPECT_EQ(part.body, "234");
  EXPECT_EQ(part.headers.get("content-range"), "bytes 2-4/10");
  range.set("range", "bytes=-3");
  EXPECT_EQ(get("/v1/artifacts/" + id, range).body, "789");
  range.set("range", "bytes=10-");
  auto outside = get("/v1/artifacts/" + id, range);
  EXPECT_TRUE(is_problem(outside, 416));
  EXPECT_EQ(outside.headers.get("content-range"), "bytes */10");

  auto head = send(http::Method::head, "/v1/artifacts/" + id, {}, {});
  EXPECT_EQ(head.status, 200u);
  EXPECT_EQ(head.headers.get("content-length"), "10");
  EXPECT_TRUE(head.body.empty());
}

TEST_F(OrchestratorArtifacts, BadAndUnknownIdsAreProblems) {
  EXPECT_TRUE(is_problem(get("/v1/artifacts/sha256:ABC"), 400));
  EXPECT_TRUE(is_problem(get("/v1/artifacts/sha256:" + std::string(64, '0')), 404));
  EXPECT_TRUE(is_problem(get("/v1/artifacts/sha256:..%2F..%2Fetc%2Fpasswd"), 404));
}

TEST_F(OrchestratorArtifacts, BodyOverTheLimitIs413AndStoresNothing) {
  auto r = post("/v1/artifacts", std::string(5000, 'x'), "application/octet-stream");
  EXPECT_TRUE(is_problem(r, 413));
  EXPECT_TRUE(is_problem(get("/v1/artifacts/sha256:" + artifacts::sha256_hex(std::string(5000, 'x'))), 404));
  // Chunked (no Content-Length): the limit applies while streaming.
  const std::string raw = "POST /v1/artifacts HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                          "1388\r\n" + std::string(5000, 'y') + "\r\n0\r\n\r\n";
  EXPECT_EQ(parse_raw(raw_exchange(service_->port(), raw, true)).status, 413u);
}

TEST_F(OrchestratorArtifacts, TruncatedBodyIs400AndStoresNothing) {
  const std::string raw = "POST /v1/artifacts HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\nonly-part";
  RawResponse r = parse_raw(raw_exchange(service_->port(), raw, true));
  EXPECT_EQ(r.status, 400u) << r.head;
  EXPECT_TRUE(matches_schema(r.body, "problem.schema.json"));
  EXPECT_TRUE(std::filesystem::is_empty(dir_ / "blobs" / "tmp"));
}

TEST_F(OrchestratorArtifacts, StalledBodyIs408WithinTheReadTimeout) {
  const std::string raw = "POST /v1/artifacts/stat HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                          "Content-Length: 50\r\n\r\n{\"ids\":";
  const auto start = std::chrono::steady_clock::now();
  RawResponse r = parse_raw(raw_exchange(service_->port(), raw, false, std::chrono::milliseconds(5000)));
  EXPECT_EQ(r.status, 408u) << r.head;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(3000));
}

TEST_F(OrchestratorArtifacts, InvalidMediaTypeIs415) {
  EXPECT_TRUE(is_problem(post("/v1/artifacts", "x", "not a type"), 415));
}

TEST_F(OrchestratorArtifacts, StatReportsWhichArtifactsExist) {
  const std::string id = nlohmann::json::parse(post("/v1/artifacts", "abc", "text/plain").body)["id"];
  const std::string missing = "sha256:" + std::string(64, 'f');
  auto r = post("/v1/artifacts/stat", nlohmann::json{{"ids", {id, missing}}}.dump(), "application/json");
  ASSERT_EQ(r.status, 200u) << r.body;
  EXPECT_TRUE(matches_schema(r.body, "artifact-stat-response.schema.json"));
  auto body = nlohmann::json::parse(r.body);
  EXPECT_EQ(body["artifacts"][0]["found"], true);
  EXPECT_EQ(body["artifacts"][0]["size"], 3);
  EXPECT_EQ(body["artifacts"][1]["found"], false);
  EXPECT_EQ(body["artifacts"][1]["id"], missing);
}

TEST_F(OrchestratorArtifacts, StatRejectsWrongContentTypeInvalidJsonAndSchemaViolations) {
  EXPECT_TRUE(is_problem(post("/v1/artifacts/stat", R"({"ids":[]})", "text/plain"), 415));
  auto invalid = post("/v1/artifacts/stat", R"({"ids": [)", "application/json");
  EXPECT_TRUE(is_problem(invalid, 400));
  auto violation = post("/v1/artifacts/stat", R"({"ids": ["sha256:nothex"]})", "application/json");
  ASSERT_TRUE(is_problem(violation, 422));
  auto problem = nlohmann::json::parse(violation.body);
  ASSERT_TRUE(problem.contains("errors"));
  EXPECT_EQ(problem["errors"][0]["pointer"], "/ids/0");
  auto missing = post("/v1/artifacts/stat", R"({"id": []})", "application/json");
  ASSERT_TRUE(is_problem(missing, 422));
  bool names_ids = false;
  const auto missing_body = nlohmann::json::parse(missing.body);
  for (const auto& e : missing_body["errors"]) names_ids |= e["pointer"] == "/ids";
  EXPECT_TRUE(names_ids) << missing.body;
  EXPECT_TRUE(is_problem(post("/v1/artifacts/stat", std::string(2 << 20, ' '), "application/json"), 413));
}

TEST_F(OrchestratorArtifacts, TokensProtectV1ButNotHealth) {
  start({"--tokens", "alpha,beta"});
  EXPECT_TRUE(is_problem(get("/v1/artifacts/sha256:" + std::string(64, '0')), 401));
  http::Headers auth;
  auth.set("authorization", "Bearer beta");
  EXPECT_EQ(get("/v1/artifacts/sha256:" + std::string(64, '0'), auth).status, 404u);
  auth.set("authorization", "Bearer gamma");
  EXPECT_EQ(get("/v1/artifacts/sha256:" + std::string(64, '0'), auth).status, 401u);
  EXPECT_EQ(get("/healthz").status, 200u);
}

}  // namespace
}  // namespace seampath::contract
