#include "seampath/http/router.hpp"

#include <algorithm>
#include <exception>

#include <spdlog/spdlog.h>

#include "seampath/http/problem.hpp"

namespace seampath::http {
namespace {

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '/') {
      ++i;
      continue;
    }
    std::size_t j = path.find('/', i);
    if (j == std::string_view::npos) j = path.size();
    out.emplace_back(path.substr(i, j - i));
    i = j;
  }
  return out;
}

bool is_param(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '{' && segment.back() == '}';
}

// Matches segments; fills params on success.
bool match_segments(const Route& route, const std::vector<std::string>& segments,
                    std::unordered_map<std::string, std::string>* params) {
  if (route.segments.size() != segments.size()) return false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& pattern = route.segments[i];
    if (is_param(pattern)) {
      if (params) (*params)[pattern.substr(1, pattern.size() - 2)] = segments[i];
    } else if (pattern != segments[i]) {
      return false;
    }
  }
  return true;
}

// Literal segments beat parameters ("/items/special" over "/items/{id}"), whatever the order
// the routes were added in.
int specificity(const Route& route) {
  return static_cast<int>(std::count_if(route.segments.begin(), route.segments.end(),
                                        [](const std::string& s) { return !is_param(s); }));
}

thread_local std::string t_request_id;

}  // namespace

std::string_view current_request_id() { return t_request_id; }

void Router::add(Method method, std::string pattern, Handler handler, RouteOptions options) {
  Route route{method, pattern, split_path(pattern), std::move(handler), std::move(options)};
  routes_.push_back(std::move(route));
}

RouteMatch Router::match(Request& req) const {
  RouteMatch result;
  const auto segments = split_path(req.path);
  std::vector<Method> allowed;
  int best = -1;
  bool best_exact = false;
  for (const Route& route : routes_) {
    if (!match_segments(route, segments, nullptr)) continue;
    result.path_exists = true;
    if (std::find(allowed.begin(), allowed.end(), route.method) == allowed.end()) {
      allowed.push_back(route.method);
    }
    // HEAD is served by the GET route when no HEAD route exists (the server drops the body).
    const bool exact = route.method == req.method;
    if (!exact && !(req.method == Method::head && route.method == Method::get)) continue;
    const int score = specificity(route);
    if (score > best || (score == best && exact && !best_exact)) {
      result.route = &route;
      best = score;
      best_exact = exact;
    }
  }
  for (Method m : allowed) {
    if (!result.allow.empty()) result.allow += ", ";
    result.allow += to_string(m);
  }
  if (result.route) {
    req.params.clear();
    match_segments(*result.route, segments, &req.params);
    req.route = result.route->pattern;
  }
  return result;
}

Response Router::invoke(const Route& route, Request& req) {
  t_request_id = req.request_id;
  struct Reset {
    ~Reset() { t_request_id.clear(); }
  } reset;
  try {
    return route.handler(req);
  } catch (const std::exception& e) {
    spdlog::error("request {}: unhandled exception in {}: {}", req.request_id, route.pattern, e.what());
  } catch (...) {
    spdlog::error("request {}: unhandled non-standard exception in {}", req.request_id, route.pattern);
  }
  return problem_response(500, "The server could not complete the request; see its log for request " +
                                   req.request_id + ".");
}

Response Router::handle(Request& req) const {
  RouteMatch m = match(req);
  if (!m.route) {
    if (m.path_exists) {
      Response r = problem_response(405, "Method " + std::string(to_string(req.method)) +
                                             " is not allowed on " + req.path + ".");
      r.headers.set("allow", m.allow);
      req.route = "unmatched";
      return r;
    }
    req.route = "unmatched";
    return problem_response(404, "No resource at " + req.path + ".");
  }
  return invoke(*m.route, req);
}

}  // namespace seampath::http
