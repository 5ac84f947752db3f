// RFC 9457 problem bodies and the Prometheus text of Metrics, checked against hand-written lines.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "seampath/http/metrics.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::http {
namespace {

using nlohmann::json;

bool has_line(const std::string& text, const std::string& line) {
  return ("\n" + text).find("\n" + line + "\n") != std::string::npos;
}

TEST(Problem, FullShapeWithFieldErrors) {
  Problem p;
  p.status = 422;
  p.type = "urn:seampath:problem:validation";
  p.detail = "two fields are wrong";
  p.errors = {{"/position/1", "must be a number"}, {"/quaternion", "is required"}};
  Response res = problem_response(p);
  EXPECT_EQ(res.status, 422u);
  EXPECT_EQ(res.headers.get("content-type"), "application/problem+json");
  const json expected = json::parse(R"({
    "type": "urn:seampath:problem:validation",
    "title": "Unprocessable Content",
    "status": 422,
    "detail": "two fields are wrong",
    "errors": [{"pointer": "/position/1", "message": "must be a number"},
               {"pointer": "/quaternion", "message": "is required"}]
  })");
  EXPECT_EQ(json::parse(res.body), expected);
}

TEST(Problem, ShortFormDefaultsTypeAndTitleAndOmitsErrors) {
  Response res = problem_response(404, "No resource at /x.");
  EXPECT_EQ(res.status, 404u);
  EXPECT_EQ(res.headers.get("content-type"), "application/problem+json");
  EXPECT_EQ(json::parse(res.body), json::parse(R"({"type": "about:blank", "title": "Not Found",
                                                  "status": 404, "detail": "No resource at /x."})"));
}

TEST(Problem, ExplicitTitleIsKept) {
  Problem p;
  p.status = 409;
  p.title = "Job already finished";
  EXPECT_EQ(json::parse(problem_response(p).body).at("title"), "Job already finished");
}

TEST(Problem, StatusTitles) {
  EXPECT_EQ(status_title(413), "Content Too Large");
  EXPECT_EQ(status_title(415), "Unsupported Media Type");
  EXPECT_EQ(status_title(503), "Service Unavailable");
  EXPECT_EQ(status_title(418), "Client Error");
  EXPECT_EQ(status_title(599), "Server Error");
}

TEST(Problem, InvalidUtf8InDetailDoesNotThrow) {
  const std::string detail = "bad id \xff\xfe\x80 end";
  Response res;
  ASSERT_NO_THROW(res = problem_response(400, detail, {{"/id\xc3", "bad \xe2\x82"}}));
  json body;
  ASSERT_NO_THROW(body = json::parse(res.body));  // the output is valid UTF-8 JSON
  const std::string out = body.at("detail").get<std::string>();
  EXPECT_EQ(out.rfind("bad id ", 0), 0u);
  EXPECT_NE(out.find("\xEF\xBF\xBD"), std::string::npos);  // U+FFFD replacement
  EXPECT_NE(out.find(" end"), std::string::npos);
  EXPECT_EQ(body.at("errors").size(), 1u);
}

class MetricsRender : public ::testing::Test {
 protected:
  void SetUp() override {
    metrics.observe("GET", "/healthz", 200, 0.0003);
    metrics.observe("GET", "/healthz", 200, 0.002);
    metrics.observe("GET", "/x", 404, 0.2);
    text = metrics.render();
  }
  Metrics metrics;
  std::string text;
};

TEST_F(MetricsRender, CountersPerMethodRouteStatus) {
  EXPECT_TRUE(has_line(text, "# TYPE seampath_http_requests_total counter")) << text;
  EXPECT_TRUE(has_line(
      text, R"(seampath_http_requests_total{method="GET",route="/healthz",status="200"} 2)"))
      << text;
  EXPECT_TRUE(has_line(text, R"(seampath_http_requests_total{method="GET",route="/x",status="404"} 1)"))
      << text;
}

TEST_F(MetricsRender, HistogramBucketsAreCumulative) {
  const std::string b = R"(seampath_http_request_duration_seconds_bucket{method="GET",route="/healthz",)";
  EXPECT_TRUE(has_line(text, "# TYPE seampath_http_request_duration_seconds histogram")) << text;
  EXPECT_TRUE(has_line(text, b + R"(le="0.0005"} 1)")) << text;
  EXPECT_TRUE(has_line(text, b + R"(le="0.001"} 1)")) << text;
  EXPECT_TRUE(has_line(text, b + R"(le="0.0025"} 2)")) << text;
  EXPECT_TRUE(has_line(text, b + R"(le="10"} 2)")) << text;
  EXPECT_TRUE(has_line(text, b + R"(le="+Inf"} 2)")) << text;
  EXPECT_TRUE(has_line(
      text, R"(seampath_http_request_duration_seconds_count{method="GET",route="/healthz"} 2)"))
      << text;
  // /x took 0.2 s: not in le="0.1", in le="0.25".
  const std::string x = R"(seampath_http_request_duration_seconds_bucket{method="GET",route="/x",)";
  EXPECT_TRUE(has_line(text, x + R"(le="0.1"} 0)")) << text;
  EXPECT_TRUE(has_line(text, x + R"(le="0.25"} 1)")) << text;
}

TEST_F(MetricsRender, SumIsTheTotalSeconds) {
  const std::string prefix = R"(seampath_http_request_duration_seconds_sum{method="GET",route="/healthz"} )";
  const std::size_t at = text.find(prefix);
  ASSERT_NE(at, std::string::npos) << text;
  const double sum = std::stod(text.substr(at + prefix.size()));
  EXPECT_NEAR(sum, 0.0023, 1e-12);
}

TEST(Metrics, EmptyRenderHasOnlyHelpAndType) {
  Metrics m;
  const std::string text = m.render();
  EXPECT_EQ(text.find("seampath_http_requests_total{"), std::string::npos);
  EXPECT_TRUE(has_line(text, "# TYPE seampath_http_requests_total counter"));
}

}  // namespace
}  // namespace seampath::http
