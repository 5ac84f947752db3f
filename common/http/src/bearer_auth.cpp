#include "bearer_auth.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "seampath/http/problem.hpp"

namespace seampath::http::detail {

std::optional<std::string_view> bearer_token(const Headers& headers) {
  auto auth = headers.get("authorization");
  if (!auth || !auth->starts_with("Bearer ")) return std::nullopt;
  return auth->substr(7);
}

BearerAuth::BearerAuth(std::vector<std::string> tokens, std::map<std::string, std::string, std::less<>> token_roles)
    : tokens_(std::move(tokens)), token_roles_(std::move(token_roles)) {}

std::optional<BearerAuth::Grant> BearerAuth::lookup(std::string_view token) const {
  if (std::find(tokens_.begin(), tokens_.end(), token) != tokens_.end()) return Grant{.every_role = true};
  if (auto it = token_roles_.find(token); it != token_roles_.end()) return Grant{.role = it->second};
  return std::nullopt;
}

std::optional<Response> BearerAuth::check(const Route& route, const Request& req) const {
  // Decided on the matched pattern, not the raw path: "//v1/x" matches "/v1/x" too.
  if ((tokens_.empty() && token_roles_.empty()) || route.options.open || !route.pattern.starts_with("/v1/")) {
    return std::nullopt;
  }
  if (auto token = bearer_token(req.headers)) {
    if (auto grant = lookup(*token)) {
      const auto& roles = route.options.roles;
      if (grant->every_role || roles.empty() || std::find(roles.begin(), roles.end(), grant->role) != roles.end()) {
        return std::nullopt;
      }
      return problem_response(
          403, fmt::format("The role '{}' may not {} {}.", grant->role, to_string(req.method), route.pattern));
    }
  }
  Response r = problem_response(401, "A valid bearer token is required for " + req.path + ".");
  r.headers.set("www-authenticate", "Bearer");
  return r;
}

}  // namespace seampath::http::detail
