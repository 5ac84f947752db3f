// parse_url: the http:// base URLs services are wired with (--cad-url and friends).
#include <gtest/gtest.h>

#include "seampath/http/client.hpp"

namespace seampath::http {
namespace {

TEST(ParseUrl, HostAndPort) {
  auto u = parse_url("http://127.0.0.1:8081");
  ASSERT_TRUE(u) << u.error();
  EXPECT_EQ(u->host, "127.0.0.1");
  EXPECT_EQ(u->port, 8081);
  EXPECT_EQ(u->base_path, "");
}

TEST(ParseUrl, DefaultPortIs80) {
  auto u = parse_url("http://cad.local");
  ASSERT_TRUE(u) << u.error();
  EXPECT_EQ(u->host, "cad.local");
  EXPECT_EQ(u->port, 80);
  EXPECT_EQ(u->base_path, "");
}

TEST(ParseUrl, BasePathWithTrailingSlashesStripped) {
  auto u = parse_url("http://gw:9000/seampath/orchestrator/");
  ASSERT_TRUE(u) << u.error();
  EXPECT_EQ(u->host, "gw");
  EXPECT_EQ(u->port, 9000);
  EXPECT_EQ(u->base_path, "/seampath/orchestrator");
  auto root = parse_url("http://gw//");
  ASSERT_TRUE(root) << root.error();
  EXPECT_EQ(root->base_path, "");
}

TEST(ParseUrl, HighestPortIsAccepted) {
  auto u = parse_url("http://h:65535");
  ASSERT_TRUE(u) << u.error();
  EXPECT_EQ(u->port, 65535);
}

TEST(ParseUrl, RejectsOtherSchemes) {
  EXPECT_FALSE(parse_url("https://127.0.0.1:8443"));
  EXPECT_FALSE(parse_url("ftp://h"));
  EXPECT_FALSE(parse_url("127.0.0.1:8080"));
}

TEST(ParseUrl, RejectsBadPorts) {
  for (const char* url : {"http://h:0", "http://h:70000", "http://h:65536", "http://h:", "http://h:8o",
                          "http://h:-1"}) {
    EXPECT_FALSE(parse_url(url)) << url;
  }
}

TEST(ParseUrl, RejectsMissingHost) {
  EXPECT_FALSE(parse_url("http://"));
  EXPECT_FALSE(parse_url("http://:8080"));
  EXPECT_FALSE(parse_url("http:///path"));
}

}  // namespace
}  // namespace seampath::http
