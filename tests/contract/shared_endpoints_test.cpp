// The contract every service shares (DESIGN.md §5, issue 2 points 4–5): /healthz, /metrics,
// /openapi.json, problem+json errors, header limits, request ids and graceful shutdown.
#include <filesystem>

#include "contract_helpers.hpp"

namespace seampath::contract {
namespace {

class SharedEndpoints : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::string name = GetParam();
    std::vector<std::string> args = {"--access-log", "false", "--read-timeout-ms", "1000"};
    dir_ = std::filesystem::temp_directory_path() / ("seampath-contract-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    if (name == "orchestrator") args.insert(args.end(), {"--data-dir", dir_.string()});
    else args.insert(args.end(), {"--artifacts-dir", dir_.string()});
    service_ = std::make_unique<ServiceProcess>(service_binary(name), args);
  }
  void TearDown() override {
    service_.reset();
    std::filesystem::remove_all(dir_);
  }
  std::filesystem::path dir_;
  std::unique_ptr<ServiceProcess> service_;
};

TEST_P(SharedEndpoints, HealthzNamesTheServiceAndMatchesItsSchema) {
  auto r = client_for(*service_).request(http::Method::get, "/healthz");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->status, 200u);
  EXPECT_EQ(r->headers.get("content-type"), "application/json");
  EXPECT_TRUE(matches_schema(r->body, "health.schema.json"));
  EXPECT_EQ(nlohmann::json::parse(r->body)["service"], GetParam());
}

TEST_P(SharedEndpoints, HeadHealthzHasTheLengthButNoBody) {
  auto get = client_for(*service_).request(http::Method::get, "/healthz");
  auto head = client_for(*service_).request(http::Method::head, "/healthz");
  ASSERT_TRUE(get && head);
  EXPECT_EQ(head->status, 200u);
  EXPECT_TRUE(head->body.empty());
  EXPECT_EQ(head->headers.get("content-length"), std::to_string(get->body.size()));
}

TEST_P(SharedEndpoints, MetricsCountRequestsPerRouteAndStatus) {
  auto c = client_for(*service_);
  ASSERT_TRUE(c.request(http::Method::get, "/healthz"));
  ASSERT_TRUE(c.request(http::Method::get, "/healthz"));
  ASSERT_TRUE(c.request(http::Method::get, "/no/such/route"));
  auto r = c.request(http::Method::get, "/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200u);
  EXPECT_NE(r->body.find(R"(seampath_http_requests_total{method="GET",route="/healthz",status="200"} 2)"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find(R"(seampath_http_requests_total{method="GET",route="unmatched",status="404"} 1)"), std::string::npos);
  EXPECT_NE(r->body.find(R"(seampath_http_request_duration_seconds_count{method="GET",route="/healthz"} 2)"), std::string::npos);
}

TEST_P(SharedEndpoints, OpenApiDocumentIsSelfContained) {
  auto r = client_for(*service_).request(http::Method::get, "/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200u);
  auto doc = nlohmann::json::parse(r->body);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  for (const char* path : {"/healthz", "/metrics", "/openapi.json"}) EXPECT_TRUE(doc["paths"].contains(path)) << path;
  // Every $ref points inside the document and resolves.
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& node) {
    if (node.is_object()) {
      for (const auto& [k, v] : node.items()) {
        if (k == "$ref") {
          const std::string ref = v.get<std::string>();
          ASSERT_TRUE(ref.starts_with("#/")) << ref;
          EXPECT_TRUE(doc.contains(nlohmann::json::json_pointer(ref.substr(1)))) << ref;
        } else {
          walk(v);
        }
      }
    } else if (node.is_array()) {
      for (const auto& item : node) walk(item);
    }
  };
  walk(doc);
}

TEST_P(SharedEndpoints, UnknownRouteIs404Problem) {
  auto r = client_for(*service_).request(http::Method::get, "/v1/nothing-here");
  ASSERT_TRUE(r);
  EXPECT_TRUE(is_problem(*r, 404));
}

TEST_P(SharedEndpoints, WrongMethodIs405WithAllow) {
  auto r = client_for(*service_).request(http::Method::del, "/healthz");
  ASSERT_TRUE(r);
  EXPECT_TRUE(is_problem(*r, 405));
  EXPECT_EQ(r->headers.get("allow"), "GET");
}

TEST_P(SharedEndpoints, RequestIdIsEchoedOrGenerated) {
  http::Headers h;
  h.set("x-request-id", "trace-42");
  auto given = client_for(*service_).request(http::Method::get, "/healthz", {}, h);
  auto generated = client_for(*service_).request(http::Method::get, "/healthz");
  ASSERT_TRUE(given && generated);
  EXPECT_EQ(given->headers.get("x-request-id"), "trace-42");
  EXPECT_EQ(generated->headers.get("x-request-id")->size(), 32u);
}

TEST_P(SharedEndpoints, OversizedHeaderIs431Problem) {
  const std::string raw = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(64 * 1024, 'a') + "\r\n\r\n";
  RawResponse r = parse_raw(raw_exchange(service_->port(), raw, false));
  EXPECT_EQ(r.status, 431u) << r.head;
  EXPECT_TRUE(matches_schema(r.body, "problem.schema.json"));
}

TEST_P(SharedEndpoints, GarbageRequestIs400Problem) {
  RawResponse r = parse_raw(raw_exchange(service_->port(), "HELLO?? \x01\x02\r\n\r\n", false));
  EXPECT_EQ(r.status, 400u) << r.head;
  EXPECT_TRUE(matches_schema(r.body, "problem.schema.json"));
}

TEST_P(SharedEndpoints, SigtermExitsCleanly) {
  ASSERT_TRUE(client_for(*service_).request(http::Method::get, "/healthz"));
  EXPECT_EQ(service_->stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(AllServices, SharedEndpoints,
                         ::testing::Values("orchestrator", "cad", "scan", "registration", "export"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace seampath::contract
