// parse_json_request: the 415 → 400 → 422 ladder every JSON handler goes through.
#include "seampath/service/json_request.hpp"

#include <gtest/gtest.h>

namespace seampath::service {
namespace {

using nlohmann::json;

constexpr const char* kPose = R"({"position": [0, 0, 300], "quaternion": [1, 0, 0, 0]})";

http::Request request(std::string body, const char* content_type) {
  http::Request r;
  r.method = http::Method::post;
  r.path = r.target = "/v1/test";
  if (content_type) r.headers.set("Content-Type", content_type);
  r.body = std::move(body);
  return r;
}

json problem_of(const tl::expected<json, http::Response>& r) {
  EXPECT_FALSE(r.has_value());
  if (r) return {};
  EXPECT_EQ(r.error().headers.get("content-type"), "application/problem+json");
  return json::parse(r.error().body);
}

TEST(ParseJsonRequest, WrongOrMissingContentTypeIs415) {
  for (const char* type : {"text/plain", "application/jsonx", "application/x-www-form-urlencoded",
                           "application/problem+json"}) {
    auto r = parse_json_request(request(kPose, type), "pose.schema.json");
    ASSERT_FALSE(r) << type;
    EXPECT_EQ(r.error().status, 415u) << type;
    EXPECT_EQ(problem_of(r).at("status"), 415) << type;
  }
  auto none = parse_json_request(request(kPose, nullptr), "pose.schema.json");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().status, 415u);
}

TEST(ParseJsonRequest, JsonWithParametersIsAccepted) {
  for (const char* type : {"application/json", "application/json; charset=utf-8", "Application/JSON",
                           "application/json;charset=UTF-8"}) {
    auto r = parse_json_request(request(kPose, type), "pose.schema.json");
    ASSERT_TRUE(r) << type << ": " << r.error().body;
    EXPECT_EQ(*r, json::parse(kPose)) << type;
  }
}

TEST(ParseJsonRequest, InvalidJsonIs400NamingTheByte) {
  auto r = parse_json_request(request(R"({"position": [0, 0,)", "application/json"), "pose.schema.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().status, 400u);
  const json p = problem_of(r);
  EXPECT_NE(p.at("detail").get<std::string>().find("byte"), std::string::npos) << p.dump();
  auto empty = parse_json_request(request("", "application/json"), "pose.schema.json");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().status, 400u);
}

TEST(ParseJsonRequest, SchemaViolationIs422WithPointers) {
  auto r = parse_json_request(request(R"({"position": [0, 0, 300]})", "application/json"),
                              "pose.schema.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().status, 422u);
  const json p = problem_of(r);
  EXPECT_EQ(p.at("status"), 422);
  EXPECT_EQ(p.at("type"), "urn:seampath:problem:validation");
  ASSERT_TRUE(p.contains("errors"));
  ASSERT_FALSE(p["errors"].empty());
  EXPECT_EQ(p["errors"][0].at("pointer"), "/quaternion") << p.dump();
  EXPECT_TRUE(p["errors"][0].contains("message"));
}

TEST(ParseJsonRequest, NestedViolationPointsIntoArray) {
  auto r = parse_json_request(
      request(R"({"position": [0, "y", 300], "quaternion": [1, 0, 0, 0]})", "application/json"),
      "pose.schema.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().status, 422u);
  const json p = problem_of(r);
  bool found = false;
  for (const auto& e : p.at("errors")) found = found || e.at("pointer") == "/position/1";
  EXPECT_TRUE(found) << p.dump();
}

TEST(IsJsonMediaType, Cases) {
  EXPECT_TRUE(is_json_media_type("application/json"));
  EXPECT_TRUE(is_json_media_type("application/json ; charset=utf-8"));
  EXPECT_FALSE(is_json_media_type(""));
  EXPECT_FALSE(is_json_media_type("application/json-seq"));
  EXPECT_FALSE(is_json_media_type("text/json"));
}

}  // namespace
}  // namespace seampath::service
