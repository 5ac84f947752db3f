#pragma once
// Transport-neutral request and response: handlers see these, never a socket or a Beast type,
// so that routing and handlers are unit-testable as plain functions (DESIGN.md §8).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace seampath::http {

enum class Method { get, head, post, put, patch, del, options, other };

std::string_view to_string(Method m);
Method method_from_string(std::string_view s);

// Header list with case-insensitive lookup; names are stored lower-case.
class Headers {
 public:
  void set(std::string_view name, std::string value);
  void add(std::string_view name, std::string value);
  std::optional<std::string_view> get(std::string_view name) const;
  const std::vector<std::pair<std::string, std::string>>& all() const { return items_; }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

// Receives a streamed request body chunk by chunk (routes with RouteOptions::sink).
class BodySink {
 public:
  virtual ~BodySink() = default;
  // Returns false to abort the upload (the sink keeps its own error for the handler).
  virtual bool write(std::string_view chunk) = 0;
};

struct Request {
  Method method = Method::get;
  std::string target;  // as received: path and query
  std::string path;    // decoded path without query
  std::map<std::string, std::string, std::less<>> query;
  Headers headers;
  std::string body;  // empty for streamed routes
  std::shared_ptr<BodySink> sink;  // set for streamed routes, after the body was fed to it
  std::unordered_map<std::string, std::string> params;  // from {name} path segments
  std::string route;  // the matched route pattern, for metrics and logs
  std::string request_id;

  std::string_view param(const std::string& name) const;
  std::optional<std::string_view> query_param(std::string_view name) const;
};

struct Response {
  unsigned status = 200;
  Headers headers;
  std::string body;
  bool close = false;  // ask the server to close the connection after this response
};

Response json_response(unsigned status, std::string body);
Response text_response(unsigned status, std::string body, std::string content_type);

// Parses "a=1&b=x%20y" into a map (percent- and plus-decoding).
std::map<std::string, std::string, std::less<>> parse_query(std::string_view query);
// Percent-decodes a path; returns nullopt for malformed escapes or an encoded NUL.
std::optional<std::string> percent_decode(std::string_view in, bool plus_as_space);

}  // namespace seampath::http
