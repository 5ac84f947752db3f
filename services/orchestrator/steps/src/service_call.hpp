#pragma once
// One JSON call to a service, with its failure classified for the engine's retry policy.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "seampath/http/client.hpp"
#include "seampath/orchestrator/job_engine.hpp"

namespace seampath::orchestrator_steps {

struct Service {
  std::string name;  // "cad", …
  std::string url;
  http::Client client;
  std::string token;  // "" = none
};

// Connection errors, timeouts, 408, 429 and 5xx are retryable; other 4xx are not (the request
// is wrong and will stay wrong). A 2xx body that is not JSON is a non-retryable failure.
orchestrator::StepOutcome call_json(const Service& service, std::string_view target, const nlohmann::json& body);

// Sent as X-Request-Id with the calls of this thread's current step ("<job id>.<step>"), so
// that the services' log lines of a job can be found by its id.
void set_call_request_id(std::string id);

// A step that cannot be built from the outputs so far (a bug or an unexpected response shape).
orchestrator::StepFailure input_failure(std::string_view service, std::string message);

// The first member found among JSON pointers, or null.
nlohmann::json first_of(const nlohmann::json& doc, std::initializer_list<const char*> pointers);

}  // namespace seampath::orchestrator_steps
