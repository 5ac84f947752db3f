// SchemaRegistry::embedded() against the real proto-json schemas; documents written by hand.
#include "seampath/json/schema.hpp"

#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "seampath/http/problem.hpp"

namespace seampath::json {
namespace {

using nlohmann::json;

const SchemaRegistry& registry() { return SchemaRegistry::embedded(); }

bool has_pointer(const std::vector<FieldError>& errors, const std::string& pointer) {
  for (const auto& e : errors) {
    if (e.pointer == pointer) return true;
  }
  return false;
}

std::string describe(const std::vector<FieldError>& errors) {
  std::string out;
  for (const auto& e : errors) out += "  '" + e.pointer + "': " + e.message + "\n";
  return out;
}

json valid_pose() { return json::parse(R"({"position": [1.5, -2, 300], "quaternion": [1, 0, 0, 0]})"); }

TEST(Schema, ValidPosePasses) {
  const auto errors = registry().validate("pose.schema.json", valid_pose());
  EXPECT_TRUE(errors.empty()) << describe(errors);
}

TEST(Schema, MissingQuaternionPointsAtIt) {
  json pose = valid_pose();
  pose.erase("quaternion");
  const auto errors = registry().validate("pose.schema.json", pose);
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(has_pointer(errors, "/quaternion")) << describe(errors);
  EXPECT_EQ(errors.front().pointer, "/quaternion") << describe(errors);
}

TEST(Schema, StringInPositionPointsAtTheElement) {
  json pose = valid_pose();
  pose["position"][1] = "two";
  const auto errors = registry().validate("pose.schema.json", pose);
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(has_pointer(errors, "/position/1")) << describe(errors);
}

TEST(Schema, WrongQuaternionLengthIsRejected) {
  json pose = valid_pose();
  pose["quaternion"] = json::array({1, 0, 0});
  const auto errors = registry().validate("pose.schema.json", pose);
  EXPECT_TRUE(has_pointer(errors, "/quaternion")) << describe(errors);
}

TEST(Schema, AdditionalPropertyIsRejected) {
  json pose = valid_pose();
  pose["scale"] = 2;
  const auto errors = registry().validate("pose.schema.json", pose);
  ASSERT_FALSE(errors.empty());
  EXPECT_TRUE(has_pointer(errors, "/scale")) << describe(errors);
}

TEST(Schema, NonObjectPoseIsRejected) {
  EXPECT_FALSE(registry().validate("pose.schema.json", json::array({1, 2, 3})).empty());
}

TEST(Schema, ArtifactIdPattern) {
  const std::string hex64(64, 'a');
  EXPECT_TRUE(registry().validate("artifact-id.schema.json", "sha256:" + hex64).empty());
  EXPECT_TRUE(registry()
                  .validate("artifact-id.schema.json",
                            "sha256:0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef")
                  .empty());
  for (const std::string& bad :
       {"sha256:" + std::string(63, 'a'), "sha256:" + std::string(65, 'a'), "sha256:" + std::string(64, 'A'),
        "md5:" + hex64, hex64, "sha256:" + std::string(63, 'a') + "g", std::string("")}) {
    EXPECT_FALSE(registry().validate("artifact-id.schema.json", bad).empty()) << bad;
  }
  EXPECT_FALSE(registry().validate("artifact-id.schema.json", 42).empty());
}

TEST(Schema, ArtifactReferencesArtifactId) {
  json a = {{"id", "sha256:" + std::string(64, 'f')}, {"size", 3}, {"media_type", "text/plain"}};
  EXPECT_TRUE(registry().validate("artifact.schema.json", a).empty());
  a["id"] = "sha256:xyz";
  EXPECT_TRUE(has_pointer(registry().validate("artifact.schema.json", a), "/id"));
}

TEST(Schema, ProblemSchemaAcceptsProblemResponseOutput) {
  const http::Response with_errors =
      http::problem_response(422, "bad field", {{"/position/1", "must be a number"}});
  const auto e1 = registry().validate("problem.schema.json", json::parse(with_errors.body));
  EXPECT_TRUE(e1.empty()) << describe(e1);

  const http::Response plain = http::problem_response(503, "busy");
  const auto e2 = registry().validate("problem.schema.json", json::parse(plain.body));
  EXPECT_TRUE(e2.empty()) << describe(e2);

  http::Problem p;
  p.status = 400;
  p.detail = "invalid utf-8 \xff here";
  const auto e3 = registry().validate("problem.schema.json", json::parse(http::problem_response(p).body));
  EXPECT_TRUE(e3.empty()) << describe(e3);
}

TEST(Schema, ProblemSchemaRejectsASuccessStatus) {
  json doc = json::parse(http::problem_response(404, "x").body);
  doc["status"] = 200;
  EXPECT_TRUE(has_pointer(registry().validate("problem.schema.json", doc), "/status"));
}

TEST(Schema, UnknownSchemaNameThrowsOutOfRange) {
  EXPECT_THROW(registry().validate("no-such.schema.json", json::object()), std::out_of_range);
  EXPECT_FALSE(registry().has("no-such.schema.json"));
  EXPECT_TRUE(registry().has("pose.schema.json"));
}

TEST(PointerSegment, EscapesTildeAndSlash) {
  EXPECT_EQ(pointer_segment("a/b~c"), "a~1b~0c");
  EXPECT_EQ(pointer_segment("plain"), "plain");
}

}  // namespace
}  // namespace seampath::json
