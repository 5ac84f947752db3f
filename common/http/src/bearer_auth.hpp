#pragma once
// The server's bearer-token policy (ServerConfig::tokens and ::token_roles against a route's
// RouteOptions::open and ::roles), apart from the socket so that it is unit-testable.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seampath/http/message.hpp"
#include "seampath/http/router.hpp"

namespace seampath::http::detail {

// The token of an "Authorization: Bearer <token>" header; nullopt without one.
std::optional<std::string_view> bearer_token(const Headers& headers);

class BearerAuth {
 public:
  // `tokens` hold every role; a token of `token_roles` holds its one role. Both empty: no tokens needed.
  BearerAuth(std::vector<std::string> tokens, std::map<std::string, std::string, std::less<>> token_roles);

  // What a known token holds: every role (a token of `tokens`) or its one role; nullopt for an unknown token.
  struct Grant {
    bool every_role = false;
    std::string_view role;  // with every_role false
  };
  std::optional<Grant> lookup(std::string_view token) const;
  // nullopt: the request may go on. Otherwise the problem to answer with: 401 (with
  // WWW-Authenticate) without a known token, 403 for a token whose role the route does not admit.
  // Only /v1 routes that are not open need a token; decided on the matched pattern, not the raw path.
  std::optional<Response> check(const Route& route, const Request& req) const;

 private:
  std::vector<std::string> tokens_;
  std::map<std::string, std::string, std::less<>> token_roles_;
};

}  // namespace seampath::http::detail
