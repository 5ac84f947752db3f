// Router::handle as a plain request → response function (no socket): matching, params,
// 404/405 problems, HEAD via GET, and exceptions mapped to a 500 without internals.
#include "seampath/http/router.hpp"

#include <set>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace seampath::http {
namespace {

using nlohmann::json;

Request make_request(Method method, std::string path) {
  Request r;
  r.method = method;
  r.target = path;
  r.path = std::move(path);
  r.request_id = "rid-test-1";
  return r;
}

Handler reply(std::string text) {
  return [text](Request&) { return text_response(200, text, "text/plain"); };
}

// "GET, POST" → {"GET", "POST"}; counts entries so duplicates show up.
std::multiset<std::string> allow_tokens(std::string_view allow) {
  std::multiset<std::string> out;
  while (!allow.empty()) {
    std::size_t comma = allow.find(',');
    std::string_view token = allow.substr(0, comma);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    out.emplace(token);
    allow = comma == std::string_view::npos ? std::string_view{} : allow.substr(comma + 1);
  }
  return out;
}

TEST(Router, MatchesLiteralRoute) {
  Router router;
  router.add(Method::get, "/healthz", reply("healthy"));
  router.add(Method::get, "/metrics", reply("metrics"));
  Request req = make_request(Method::get, "/metrics");
  Response res = router.handle(req);
  EXPECT_EQ(res.status, 200u);
  EXPECT_EQ(res.body, "metrics");
  EXPECT_EQ(req.route, "/metrics");
}

TEST(Router, FillsParamsFromBracedSegments) {
  Router router;
  std::string seen_id, seen_rev;
  router.add(Method::get, "/v1/meshes/{mesh_id}/revisions/{rev}", [&](Request& r) {
    seen_id = std::string(r.param("mesh_id"));
    seen_rev = std::string(r.param("rev"));
    return text_response(200, "ok", "text/plain");
  });
  Request req = make_request(Method::get, "/v1/meshes/m-42/revisions/7");
  EXPECT_EQ(router.handle(req).status, 200u);
  EXPECT_EQ(seen_id, "m-42");
  EXPECT_EQ(seen_rev, "7");
  EXPECT_EQ(req.params.size(), 2u);
  EXPECT_EQ(req.route, "/v1/meshes/{mesh_id}/revisions/{rev}");
}

TEST(Router, UnknownPathIs404Problem) {
  Router router;
  router.add(Method::get, "/v1/artifacts/{id}", reply("artifact"));
  for (const char* path : {"/nope", "/v1/artifacts", "/v1/artifacts/a/b", "/"}) {
    Request req = make_request(Method::get, path);
    Response res = router.handle(req);
    EXPECT_EQ(res.status, 404u) << path;
    EXPECT_EQ(res.headers.get("content-type"), "application/problem+json") << path;
    EXPECT_EQ(json::parse(res.body).at("status"), 404) << path;
    EXPECT_EQ(req.route, "unmatched") << path;
  }
}

TEST(Router, WrongMethodIs405WithAllowListingEveryMethodOfThePath) {
  Router router;
  router.add(Method::get, "/items/{id}", reply("get"));
  router.add(Method::post, "/items/{id}", reply("post"));
  router.add(Method::del, "/items/{id}", reply("delete"));
  router.add(Method::put, "/other/{id}", reply("other"));  // another path: not in Allow
  Request req = make_request(Method::put, "/items/3");
  Response res = router.handle(req);
  EXPECT_EQ(res.status, 405u);
  EXPECT_EQ(res.headers.get("content-type"), "application/problem+json");
  ASSERT_TRUE(res.headers.get("allow"));
  EXPECT_EQ(allow_tokens(*res.headers.get("allow")),
            (std::multiset<std::string>{"DELETE", "GET", "POST"}));
  EXPECT_EQ(json::parse(res.body).at("status"), 405);
}

TEST(Router, AllowHasNoDuplicatesWhenLiteralAndParamRoutesOverlap) {
  Router router;
  router.add(Method::get, "/items/{id}", reply("param"));
  router.add(Method::get, "/items/special", reply("literal"));
  router.add(Method::put, "/items/{id}", reply("put"));
  Request req = make_request(Method::del, "/items/special");
  Response res = router.handle(req);
  EXPECT_EQ(res.status, 405u);
  ASSERT_TRUE(res.headers.get("allow"));
  EXPECT_EQ(allow_tokens(*res.headers.get("allow")), (std::multiset<std::string>{"GET", "PUT"}));
}

TEST(Router, LiteralRouteRegisteredFirstIsNotShadowedByLaterParamRoute) {
  Router router;
  router.add(Method::get, "/items/special", reply("literal"));
  router.add(Method::get, "/items/{id}", reply("param"));
  Request req = make_request(Method::get, "/items/special");
  EXPECT_EQ(router.handle(req).body, "literal");
  Request other = make_request(Method::get, "/items/9");
  EXPECT_EQ(router.handle(other).body, "param");
}

TEST(Router, HeadIsServedByTheGetRoute) {
  Router router;
  router.add(Method::get, "/healthz", reply("healthy"));
  Request req = make_request(Method::head, "/healthz");
  Response res = router.handle(req);
  EXPECT_EQ(res.status, 200u);
  EXPECT_EQ(res.body, "healthy");  // the server, not the router, drops a HEAD body
  EXPECT_EQ(req.route, "/healthz");
}

TEST(Router, ExplicitHeadRouteWinsOverGetInEitherOrder) {
  for (bool head_first : {false, true}) {
    Router router;
    if (head_first) router.add(Method::head, "/a", reply("head"));
    router.add(Method::get, "/a", reply("get"));
    if (!head_first) router.add(Method::head, "/a", reply("head"));
    Request head = make_request(Method::head, "/a");
    EXPECT_EQ(router.handle(head).body, "head") << "head_first=" << head_first;
    Request get = make_request(Method::get, "/a");
    EXPECT_EQ(router.handle(get).body, "get") << "head_first=" << head_first;
  }
}

TEST(Router, PostIsNotServedByGet) {
  Router router;
  router.add(Method::get, "/a", reply("get"));
  Request req = make_request(Method::post, "/a");
  EXPECT_EQ(router.handle(req).status, 405u);
}

TEST(Router, HandlerExceptionBecomes500WithoutItsText) {
  Router router;
  router.add(Method::get, "/boom", [](Request&) -> Response {
    throw std::runtime_error("db password hunter2 at /var/secret");
  });
  Request req = make_request(Method::get, "/boom");
  Response res = router.handle(req);
  EXPECT_EQ(res.status, 500u);
  EXPECT_EQ(res.headers.get("content-type"), "application/problem+json");
  EXPECT_EQ(res.body.find("hunter2"), std::string::npos);
  EXPECT_EQ(res.body.find("/var/secret"), std::string::npos);
  const json body = json::parse(res.body);
  EXPECT_EQ(body.at("status"), 500);
  EXPECT_EQ(body.at("title"), "Internal Server Error");
  // The detail names the request id so the log line can be found.
  EXPECT_NE(body.at("detail").get<std::string>().find("rid-test-1"), std::string::npos);
}

TEST(Router, NonStandardExceptionAlsoBecomes500) {
  Router router;
  router.add(Method::get, "/boom", [](Request&) -> Response { throw 42; });
  Request req = make_request(Method::get, "/boom");
  EXPECT_EQ(router.handle(req).status, 500u);
}

TEST(Router, CurrentRequestIdIsSetOnlyWhileTheHandlerRuns) {
  Router router;
  std::string inside;
  router.add(Method::get, "/id", [&](Request&) {
    inside = std::string(current_request_id());
    return text_response(200, "", "text/plain");
  });
  Request req = make_request(Method::get, "/id");
  router.handle(req);
  EXPECT_EQ(inside, "rid-test-1");
  EXPECT_EQ(current_request_id(), "");
}

}  // namespace
}  // namespace seampath::http
