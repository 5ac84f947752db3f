#pragma once
// Method + path-pattern routing ("/v1/artifacts/{id}"), with per-route limits. Router::handle is
// the whole request → response function, so it is the unit-test seam below the socket.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seampath/http/message.hpp"

namespace seampath::http {

using Handler = std::function<Response(Request&)>;
// Creates the sink a streamed body is written to; may reject the request up front.
using SinkFactory = std::function<std::shared_ptr<BodySink>(const Request&)>;

struct RouteOptions {
  std::size_t max_body_bytes = 0;  // 0: the server's default limit
  bool offload = true;             // run on the worker pool (false: cheap, run on the I/O thread)
  bool open = false;               // reachable without a token even when tokens are configured
  SinkFactory sink;                // set: the body is streamed into the sink, not buffered
  std::vector<std::string> roles;  // with role tokens configured: the roles admitted (empty: any token)
};

struct Route {
  Method method;
  std::string pattern;
  std::vector<std::string> segments;
  Handler handler;
  RouteOptions options;
};

struct RouteMatch {
  const Route* route = nullptr;        // null: no route for this method
  bool path_exists = false;            // some method matches this path (→ 405, not 404)
  std::string allow;                   // "GET, HEAD" for 405 responses
};

class Router {
 public:
  void add(Method method, std::string pattern, Handler handler, RouteOptions options = {});
  // Finds the route and fills req.params / req.route on success.
  RouteMatch match(Request& req) const;
  // Dispatches a request whose body has been read: 404/405 problems, 500 on exceptions.
  Response handle(Request& req) const;
  // Runs the matched route's handler; exceptions become a 500 problem without internals.
  static Response invoke(const Route& route, Request& req);

  const std::vector<Route>& routes() const { return routes_; }

 private:
  std::vector<Route> routes_;
};

// The id of the request whose handler runs on this thread ("" outside handlers), for log lines.
std::string_view current_request_id();

}  // namespace seampath::http
