#include "seampath/service/json_request.hpp"

#include <fmt/format.h>

#include "seampath/http/problem.hpp"
#include "seampath/json/schema.hpp"

namespace seampath::service {

bool is_json_media_type(std::string_view content_type) {
  std::string_view type = content_type.substr(0, content_type.find(';'));
  while (!type.empty() && type.back() == ' ') type.remove_suffix(1);
  if (type.size() != 16) return false;
  std::string lower(type);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == "application/json";
}

tl::expected<nlohmann::json, http::Response> parse_json_request(const http::Request& req,
                                                                std::string_view schema) {
  auto content_type = req.headers.get("content-type");
  if (!content_type || !is_json_media_type(*content_type)) {
    return tl::unexpected(http::problem_response(
        415, fmt::format("Expected Content-Type application/json, got '{}'.", content_type.value_or(""))));
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(req.body);
  } catch (const nlohmann::json::parse_error& e) {
    return tl::unexpected(
        http::problem_response(400, fmt::format("The body is not valid JSON (at byte {}).", e.byte)));
  }
  auto errors = json::SchemaRegistry::embedded().validate(schema, doc);
  if (!errors.empty()) {
    http::Problem p;
    p.status = 422;
    p.type = "urn:seampath:problem:validation";
    p.detail = fmt::format("The body does not match {}: {} at '{}'.", schema, errors.front().message,
                           errors.front().pointer);
    p.errors = std::move(errors);
    return tl::unexpected(http::problem_response(p));
  }
  return doc;
}

http::Response json_ok(unsigned status, const nlohmann::json& body) {
  return http::json_response(status, body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace seampath::service
