// The bearer-token policy on its own (common/http/src/bearer_auth): the Authorization header,
// tokens with every role or one, and 401/403 against a route's RouteOptions::open and ::roles.
#include "bearer_auth.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace seampath::http::detail {
namespace {

using nlohmann::json;

Route make_route(Method method, std::string pattern, RouteOptions options = {}) {
  Route r;
  r.method = method;
  r.pattern = std::move(pattern);
  r.options = std::move(options);
  return r;
}

Request make_request(Method method, std::string path, std::string authorization = "") {
  Request r;
  r.method = method;
  r.target = path;
  r.path = std::move(path);
  if (!authorization.empty()) r.headers.set("Authorization", std::move(authorization));
  return r;
}

RouteOptions roles(std::vector<std::string> admitted) {
  RouteOptions o;
  o.roles = std::move(admitted);
  return o;
}

BearerAuth cell_tokens() { return BearerAuth({"all-roles"}, {{"op-1", "operator"}, {"view-1", "viewer"}}); }

void expect_unauthorized(const std::optional<Response>& denied, std::string_view path) {
  ASSERT_TRUE(denied);
  EXPECT_EQ(denied->status, 401u);
  EXPECT_EQ(denied->headers.get("www-authenticate"), "Bearer");
  EXPECT_EQ(denied->headers.get("content-type"), "application/problem+json");
  EXPECT_EQ(json::parse(denied->body).at("detail"), "A valid bearer token is required for " + std::string(path) + ".");
}

TEST(BearerToken, ReadsTheTokenAfterTheBearerScheme) {
  Headers h;
  EXPECT_FALSE(bearer_token(h));
  h.set("Authorization", "Bearer tok-1");
  EXPECT_EQ(bearer_token(h), "tok-1");
  h.set("authorization", "Bearer ");
  EXPECT_EQ(bearer_token(h), "");
  h.set("Authorization", "Basic dXNlcjpwYXNz");
  EXPECT_FALSE(bearer_token(h));
  h.set("Authorization", "bearer tok-1");  // the scheme as the server has always compared it
  EXPECT_FALSE(bearer_token(h));
  h.set("Authorization", "Bearer");
  EXPECT_FALSE(bearer_token(h));
}

TEST(BearerAuth, LooksUpTokensWithEveryRoleOrOne) {
  BearerAuth auth = cell_tokens();
  auto all = auth.lookup("all-roles");
  ASSERT_TRUE(all);
  EXPECT_TRUE(all->every_role);
  auto op = auth.lookup("op-1");
  ASSERT_TRUE(op);
  EXPECT_FALSE(op->every_role);
  EXPECT_EQ(op->role, "operator");
  EXPECT_FALSE(auth.lookup("op-2"));
  EXPECT_FALSE(auth.lookup(""));
}

TEST(BearerAuth, NoTokensConfiguredAdmitsEveryRequest) {
  BearerAuth auth({}, {});
  const Route route = make_route(Method::post, "/v1/jobs", roles({"operator"}));
  EXPECT_FALSE(auth.check(route, make_request(Method::post, "/v1/jobs")));
}

TEST(BearerAuth, OpenRoutesAndRoutesOutsideV1NeedNoToken) {
  BearerAuth auth = cell_tokens();
  RouteOptions open;
  open.open = true;
  EXPECT_FALSE(auth.check(make_route(Method::get, "/v1/health", open), make_request(Method::get, "/v1/health")));
  EXPECT_FALSE(auth.check(make_route(Method::get, "/metrics"), make_request(Method::get, "/metrics")));
  EXPECT_FALSE(auth.check(make_route(Method::get, "/v1"), make_request(Method::get, "/v1")));
}

TEST(BearerAuth, DecidesOnTheRoutePatternNotTheRawPath) {
  BearerAuth auth = cell_tokens();
  expect_unauthorized(auth.check(make_route(Method::get, "/v1/jobs"), make_request(Method::get, "//v1/jobs")),
                      "//v1/jobs");
}

TEST(BearerAuth, MissingMalformedOrUnknownTokensAre401) {
  BearerAuth auth = cell_tokens();
  const Route route = make_route(Method::get, "/v1/jobs/{id}");
  expect_unauthorized(auth.check(route, make_request(Method::get, "/v1/jobs/j1")), "/v1/jobs/j1");
  expect_unauthorized(auth.check(route, make_request(Method::get, "/v1/jobs/j1", "Basic op-1")), "/v1/jobs/j1");
  expect_unauthorized(auth.check(route, make_request(Method::get, "/v1/jobs/j1", "Bearer op-2")), "/v1/jobs/j1");
  expect_unauthorized(auth.check(route, make_request(Method::get, "/v1/jobs/j1", "Bearer ")), "/v1/jobs/j1");
}

TEST(BearerAuth, RoutesWithoutRolesAdmitEveryKnownToken) {
  BearerAuth auth = cell_tokens();
  const Route route = make_route(Method::get, "/v1/jobs");
  for (const char* token : {"all-roles", "op-1", "view-1"}) {
    EXPECT_FALSE(auth.check(route, make_request(Method::get, "/v1/jobs", std::string("Bearer ") + token))) << token;
  }
}

TEST(BearerAuth, RoutesWithRolesAdmitThoseRolesAndTokensWithEveryRole) {
  BearerAuth auth = cell_tokens();
  const Route route = make_route(Method::post, "/v1/jobs", roles({"operator"}));
  EXPECT_FALSE(auth.check(route, make_request(Method::post, "/v1/jobs", "Bearer op-1")));
  EXPECT_FALSE(auth.check(route, make_request(Method::post, "/v1/jobs", "Bearer all-roles")));

  auto denied = auth.check(route, make_request(Method::post, "/v1/jobs", "Bearer view-1"));
  ASSERT_TRUE(denied);
  EXPECT_EQ(denied->status, 403u);
  EXPECT_FALSE(denied->headers.get("www-authenticate"));
  auto body = json::parse(denied->body);
  EXPECT_EQ(body.at("status"), 403);
  EXPECT_EQ(body.at("detail"), "The role 'viewer' may not POST /v1/jobs.");

  const Route either = make_route(Method::post, "/v1/notes", roles({"viewer", "operator"}));
  EXPECT_FALSE(auth.check(either, make_request(Method::post, "/v1/notes", "Bearer view-1")));
}

TEST(BearerAuth, RoleTokensAloneStillRequireATokenEverywhereUnderV1) {
  BearerAuth auth({}, {{"view-1", "viewer"}});
  const Route route = make_route(Method::get, "/v1/jobs");
  expect_unauthorized(auth.check(route, make_request(Method::get, "/v1/jobs")), "/v1/jobs");
  EXPECT_FALSE(auth.check(route, make_request(Method::get, "/v1/jobs", "Bearer view-1")));
}

}  // namespace
}  // namespace seampath::http::detail
