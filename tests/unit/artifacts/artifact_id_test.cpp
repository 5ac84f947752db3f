#include "seampath/artifacts/artifact_id.hpp"

#include <string>
#include <unordered_set>

#include <gtest/gtest.h>

namespace seampath::artifacts {
namespace {

const std::string hex64 = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";

TEST(ArtifactId, ParsesCanonicalId) {
  auto id = ArtifactId::parse("sha256:" + hex64);
  ASSERT_TRUE(id) << id.error().message;
  EXPECT_EQ(id->hex(), hex64);
  EXPECT_EQ(id->str(), "sha256:" + hex64);
}

TEST(ArtifactId, FromHexMatchesParse) {
  auto a = ArtifactId::from_hex(hex64);
  auto b = ArtifactId::parse("sha256:" + hex64);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
  EXPECT_EQ(std::hash<ArtifactId>{}(*a), std::hash<ArtifactId>{}(*b));
}

TEST(ArtifactId, RejectsMalformedIds) {
  std::string upper = hex64;
  upper[0] = 'E';
  std::string with_nul = hex64;
  with_nul[10] = '\0';
  const std::string rejected[] = {
      "sha256:../../etc/passwd",
      "sha256:" + upper,
      "sha256:" + hex64.substr(0, 63),
      "sha256:" + hex64 + "0",
      "sha256:" + with_nul,
      "sha256:" + hex64.substr(0, 62) + "/x",
      "SHA256:" + hex64,
      "sha512:" + hex64,
      "sha256" + hex64,
      hex64,
      "sha256:",
      "",
  };
  for (const auto& text : rejected) {
    auto id = ArtifactId::parse(text);
    ASSERT_FALSE(id) << text;
    EXPECT_EQ(id.error().code, ErrorCode::invalid_id);
  }
  EXPECT_FALSE(ArtifactId::from_hex(upper));
  EXPECT_FALSE(ArtifactId::from_hex("sha256:" + hex64));
}

TEST(ArtifactId, ErrorMessageDoesNotEchoControlBytes) {
  auto id = ArtifactId::parse(std::string("sha256:\n\0x", 10));
  ASSERT_FALSE(id);
  EXPECT_EQ(id.error().message.find('\n'), std::string::npos);
  EXPECT_EQ(id.error().message.find('\0'), std::string::npos);
}

TEST(ArtifactId, UsableAsHashKey) {
  std::unordered_set<ArtifactId> ids;
  ids.insert(*ArtifactId::from_hex(hex64));
  ids.insert(*ArtifactId::from_hex(hex64));
  EXPECT_EQ(ids.size(), 1u);
}

}  // namespace
}  // namespace seampath::artifacts
