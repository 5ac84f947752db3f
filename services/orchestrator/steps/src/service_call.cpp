#include "service_call.hpp"

#include <fmt/format.h>

namespace seampath::orchestrator_steps {

using orchestrator::StepFailure;

namespace {
thread_local std::string call_request_id;
}  // namespace

void set_call_request_id(std::string id) { call_request_id = std::move(id); }

orchestrator::StepOutcome call_json(const Service& service, std::string_view target, const nlohmann::json& body) {
  http::Headers headers;
  headers.set("content-type", "application/json");
  headers.set("accept", "application/json");
  if (!service.token.empty()) headers.set("authorization", "Bearer " + service.token);
  if (!call_request_id.empty()) headers.set("x-request-id", call_request_id);
  auto res = service.client.request(http::Method::post, target,
                                    body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), headers);
  if (!res) {
    return tl::make_unexpected(StepFailure{true, service.name,
                                           fmt::format("{} service ({}) unreachable: {}", service.name, service.url, res.error()), 0});
  }
  auto doc = nlohmann::json::parse(res->body, nullptr, false);
  if (res->status >= 200 && res->status < 300) {
    if (doc.is_discarded()) {
      return tl::make_unexpected(StepFailure{false, service.name,
                                             fmt::format("{} service answered POST {} with a body that is not JSON", service.name, target),
                                             res->status});
    }
    return doc;
  }
  const bool retryable = res->status >= 500 || res->status == 408 || res->status == 429;
  std::string detail = doc.is_object() ? doc.value("detail", doc.value("title", std::string())) : std::string();
  if (doc.is_object() && doc.contains("errors") && doc["errors"].is_array() && !doc["errors"].empty()) {
    const auto& e = doc["errors"][0];
    if (e.is_object()) detail += fmt::format(" ({}: {})", e.value("pointer", ""), e.value("message", ""));
  }
  if (detail.empty()) detail = res->body.substr(0, 200);
  return tl::make_unexpected(StepFailure{retryable, service.name,
                                         fmt::format("{} service answered POST {} with {}: {}", service.name, target, res->status, detail),
                                         res->status});
}

StepFailure input_failure(std::string_view service, std::string message) {
  return StepFailure{false, std::string(service), std::move(message), 0};
}

nlohmann::json first_of(const nlohmann::json& doc, std::initializer_list<const char*> pointers) {
  for (const char* p : pointers) {
    const nlohmann::json::json_pointer ptr(p);
    if (doc.contains(ptr) && !doc.at(ptr).is_null()) return doc.at(ptr);
  }
  return nullptr;
}

}  // namespace seampath::orchestrator_steps
