// Percent-decoding, query parsing and the case-insensitive header list. Expected strings are
// decoded by hand from the escapes (%41 = 'A', %20 = ' ', %2F = '/').
#include "seampath/http/message.hpp"

#include <gtest/gtest.h>

namespace seampath::http {
namespace {

using Query = std::map<std::string, std::string, std::less<>>;

TEST(PercentDecode, DecodesEscapesOfBothCases) {
  EXPECT_EQ(percent_decode("a%20b", false), "a b");
  EXPECT_EQ(percent_decode("%41%62c", false), "Abc");
  EXPECT_EQ(percent_decode("%2f%2F", false), "//");
  EXPECT_EQ(percent_decode("/v1/artifacts/sha256%3Aab", false), "/v1/artifacts/sha256:ab");
  EXPECT_EQ(percent_decode("", false), "");
  EXPECT_EQ(percent_decode("%C3%A9", false), "\xC3\xA9");  // UTF-8 é, bytes kept as is
}

TEST(PercentDecode, RejectsNonHexEscape) {
  EXPECT_EQ(percent_decode("%G1", false), std::nullopt);
  EXPECT_EQ(percent_decode("%1G", false), std::nullopt);
  EXPECT_EQ(percent_decode("a%zzb", true), std::nullopt);
}

TEST(PercentDecode, RejectsTruncatedEscape) {
  EXPECT_EQ(percent_decode("%4", false), std::nullopt);
  EXPECT_EQ(percent_decode("abc%4", false), std::nullopt);
  EXPECT_EQ(percent_decode("%", false), std::nullopt);
  EXPECT_EQ(percent_decode("abc%", true), std::nullopt);
  // A complete escape at the very end is fine.
  EXPECT_EQ(percent_decode("abc%41", false), "abcA");
}

TEST(PercentDecode, RejectsEncodedNul) {
  EXPECT_EQ(percent_decode("%00", false), std::nullopt);
  EXPECT_EQ(percent_decode("/a%00b", false), std::nullopt);
  EXPECT_EQ(percent_decode("x=%00", true), std::nullopt);
}

TEST(PercentDecode, PlusIsSpaceOnlyWhenAsked) {
  EXPECT_EQ(percent_decode("a+b", false), "a+b");
  EXPECT_EQ(percent_decode("a+b", true), "a b");
  // An encoded plus is always a plus.
  EXPECT_EQ(percent_decode("a%2Bb", true), "a+b");
}

TEST(ParseQuery, SplitsPairsAndDecodes) {
  EXPECT_EQ(parse_query("a=1&b=x%20y&c=d+e"), (Query{{"a", "1"}, {"b", "x y"}, {"c", "d e"}}));
}

TEST(ParseQuery, KeyWithoutValueAndEmptyPairs) {
  EXPECT_EQ(parse_query("flag&&n=2&"), (Query{{"flag", ""}, {"n", "2"}}));
  EXPECT_EQ(parse_query(""), Query{});
  EXPECT_EQ(parse_query("k=a=b"), (Query{{"k", "a=b"}}));  // only the first '=' splits
  EXPECT_EQ(parse_query("e="), (Query{{"e", ""}}));
}

TEST(ParseQuery, DropsMalformedPairsButKeepsTheRest) {
  EXPECT_EQ(parse_query("bad=%G1&ok=1&nul=%00&k%4=v"), (Query{{"ok", "1"}}));
}

TEST(Headers, LookupIsCaseInsensitive) {
  Headers h;
  h.set("Content-Type", "application/json");
  EXPECT_EQ(h.get("content-type"), "application/json");
  EXPECT_EQ(h.get("CONTENT-TYPE"), "application/json");
  EXPECT_EQ(h.get("Content-Length"), std::nullopt);
  ASSERT_EQ(h.all().size(), 1u);
  EXPECT_EQ(h.all()[0].first, "content-type");  // stored lower-case
}

TEST(Headers, SetReplacesEveryPreviousValue) {
  Headers h;
  h.add("X-Tag", "one");
  h.add("x-tag", "two");
  h.set("X-TAG", "three");
  ASSERT_EQ(h.all().size(), 1u);
  EXPECT_EQ(h.get("x-tag"), "three");
}

TEST(Headers, AddAppendsAndGetReturnsTheFirst) {
  Headers h;
  h.set("Accept", "text/plain");
  h.add("ACCEPT", "application/json");
  h.add("Vary", "origin");
  ASSERT_EQ(h.all().size(), 3u);
  EXPECT_EQ(h.all()[1].first, "accept");
  EXPECT_EQ(h.all()[1].second, "application/json");
  EXPECT_EQ(h.get("accept"), "text/plain");
  EXPECT_EQ(h.get("vary"), "origin");
}

TEST(Methods, RoundTripThroughStrings) {
  EXPECT_EQ(to_string(Method::del), "DELETE");
  EXPECT_EQ(method_from_string("PATCH"), Method::patch);
  EXPECT_EQ(method_from_string("get"), Method::other);  // methods are case-sensitive
  EXPECT_EQ(method_from_string("BREW"), Method::other);
}

TEST(Request, QueryParamAndMissingParam) {
  Request r;
  r.query = parse_query("limit=10");
  EXPECT_EQ(r.query_param("limit"), "10");
  EXPECT_EQ(r.query_param("offset"), std::nullopt);
  EXPECT_EQ(r.param("id"), "");
}

}  // namespace
}  // namespace seampath::http
