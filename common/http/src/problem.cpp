#include "seampath/http/problem.hpp"

#include <nlohmann/json.hpp>

namespace seampath::http {

std::string_view status_title(unsigned status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 411: return "Length Required";
    case 412: return "Precondition Failed";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 416: return "Range Not Satisfiable";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 502: return "Bad Gateway";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return status < 500 ? "Client Error" : "Server Error";
  }
}

Response problem_response(const Problem& p) {
  nlohmann::json body = {
      {"type", p.type},
      {"title", p.title.empty() ? std::string(status_title(p.status)) : p.title},
      {"status", p.status},
      {"detail", p.detail},
  };
  if (!p.errors.empty()) {
    auto& errors = body["errors"] = nlohmann::json::array();
    for (const auto& e : p.errors) errors.push_back({{"pointer", e.pointer}, {"message", e.message}});
  }
  // Replacement of invalid UTF-8 keeps a hostile input from turning an error into a crash.
  return text_response(p.status, body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                       "application/problem+json");
}

Response problem_response(unsigned status, std::string detail, std::vector<FieldProblem> errors) {
  Problem p;
  p.status = status;
  p.detail = std::move(detail);
  p.errors = std::move(errors);
  return problem_response(p);
}

Response field_problem(std::string pointer, std::string message) {
  Problem p;
  p.status = 422;
  p.type = "urn:seampath:problem:validation";
  p.detail = message + " (at '" + pointer + "')";
  p.errors.push_back({std::move(pointer), std::move(message)});
  return problem_response(p);
}

}  // namespace seampath::http
