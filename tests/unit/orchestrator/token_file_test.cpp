// The orchestrator's --tokens-file format (common/service/token_file): lines or JSON, roles
// checked, typos refused at start-up rather than locking every operator out.
#include "seampath/service/token_file.hpp"

#include <gtest/gtest.h>

namespace seampath::service {
namespace {

TEST(TokenFile, ReadsLinesWithComments) {
  auto roles = parse_token_roles("# cell 7\nop-1 operator\n\n  view-1   viewer  # HMI wall screen\n");
  ASSERT_TRUE(roles) << roles.error();
  EXPECT_EQ(roles->size(), 2u);
  EXPECT_EQ(roles->at("op-1"), "operator");
  EXPECT_EQ(roles->at("view-1"), "viewer");
}

TEST(TokenFile, ReadsAJsonObject) {
  auto roles = parse_token_roles(R"( {"a": "operator", "b": "viewer"} )");
  ASSERT_TRUE(roles) << roles.error();
  EXPECT_EQ(roles->at("b"), "viewer");
}

TEST(TokenFile, RefusesUnknownRolesDuplicatesAndEmptyFiles) {
  EXPECT_FALSE(parse_token_roles("t admin\n"));
  EXPECT_FALSE(parse_token_roles("t operator\nt viewer\n"));
  EXPECT_FALSE(parse_token_roles("t\n"));
  EXPECT_FALSE(parse_token_roles("t operator extra\n"));
  EXPECT_FALSE(parse_token_roles("# nothing\n"));
  EXPECT_FALSE(parse_token_roles(R"({"t": 1})"));
  EXPECT_FALSE(parse_token_roles("{not json"));
  EXPECT_FALSE(load_token_roles("/nonexistent/tokens"));
  auto error = parse_token_roles("a operator\nb admin\n");
  ASSERT_FALSE(error);
  EXPECT_NE(error.error().find("line 2"), std::string::npos);
}

}  // namespace
}  // namespace seampath::service
