// bundled_openapi: every service document stands alone (shared paths merged, refs internal and
// resolvable), walked with nlohmann json_pointer rather than with the bundler's own logic.
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "seampath/json/schema.hpp"

namespace seampath::json {
namespace {

using nlohmann::json;

void collect_refs(const json& node, const std::string& where, std::vector<std::pair<std::string, std::string>>& out) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "$ref" && value.is_string()) out.emplace_back(where, value.get<std::string>());
      collect_refs(value, where + "/" + key, out);
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) collect_refs(node[i], where + "/" + std::to_string(i), out);
  }
}

class BundledOpenApi : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledOpenApi, HasTheSharedEndpoints) {
  const json doc = bundled_openapi(GetParam());
  ASSERT_TRUE(doc.contains("paths"));
  for (const char* path : {"/healthz", "/metrics", "/openapi.json"}) {
    ASSERT_TRUE(doc["paths"].contains(path)) << GetParam() << " lacks " << path;
    EXPECT_TRUE(doc["paths"][path].contains("get")) << path;
  }
  EXPECT_EQ(doc.at("openapi"), "3.1.0");
}

TEST_P(BundledOpenApi, EveryRefIsInternalAndResolves) {
  const json doc = bundled_openapi(GetParam());
  std::vector<std::pair<std::string, std::string>> refs;
  collect_refs(doc, "", refs);
  ASSERT_FALSE(refs.empty());  // every document refers at least to the health and problem schemas
  for (const auto& [where, ref] : refs) {
    ASSERT_TRUE(ref.starts_with("#/")) << "external or odd $ref '" << ref << "' at " << where;
    const json::json_pointer target(ref.substr(1));
    EXPECT_TRUE(doc.contains(target)) << "dangling $ref '" << ref << "' at " << where;
  }
}

TEST_P(BundledOpenApi, InlinesTheHealthAndProblemSchemas) {
  const json doc = bundled_openapi(GetParam());
  const json::json_pointer health("/paths/~1healthz/get/responses/200/content/application~1json/schema/$ref");
  ASSERT_TRUE(doc.contains(health));
  const json::json_pointer target(doc[health].get<std::string>().substr(1));
  ASSERT_TRUE(doc.contains(target));
  EXPECT_EQ(doc[target].at("required"), json::parse(R"(["status", "service", "version"])"));
  EXPECT_FALSE(doc[target].contains("$schema"));
  const json::json_pointer problem("/components/responses/Problem/content/application~1problem+json/schema/$ref");
  ASSERT_TRUE(doc.contains(problem));
  const json::json_pointer problem_target(doc[problem].get<std::string>().substr(1));
  ASSERT_TRUE(doc.contains(problem_target));
  EXPECT_EQ(doc[problem_target].at("title"), "Problem details (RFC 9457)");
}

INSTANTIATE_TEST_SUITE_P(Services, BundledOpenApi,
                         ::testing::Values("orchestrator", "cad", "scan", "registration", "export"));

TEST(BundledOpenApiOrchestrator, KeepsItsOwnPathsAndInlinesNestedRefs) {
  const json doc = bundled_openapi("orchestrator");
  EXPECT_TRUE(doc["paths"].contains("/v1/artifacts"));
  EXPECT_TRUE(doc["paths"].contains("/v1/artifacts/{id}"));
  // artifact.schema.json refers to artifact-id.schema.json; both must be present.
  std::vector<std::pair<std::string, std::string>> refs;
  collect_refs(doc, "", refs);
  bool saw_artifact = false, saw_artifact_id = false;
  for (const auto& [where, ref] : refs) {
    const json& target = doc[json::json_pointer(ref.substr(1))];
    if (target.is_object() && target.value("title", "") == "Artifact") saw_artifact = true;
    if (target.is_object() && target.value("title", "") == "Artifact id") saw_artifact_id = true;
  }
  EXPECT_TRUE(saw_artifact);
  EXPECT_TRUE(saw_artifact_id);
}

TEST(BundledOpenApiUnknown, ThrowsOutOfRange) {
  EXPECT_THROW(bundled_openapi("no-such-service"), std::out_of_range);
}

}  // namespace
}  // namespace seampath::json
