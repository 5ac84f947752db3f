#pragma once
// The job and step records that the job store keeps and the API shows (DESIGN.md §5).
// Requests, step outputs, results and errors stay JSON documents: they are what the services
// exchange, and the store keeps them verbatim so a restarted orchestrator resumes from them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace seampath::orchestrator {

// queued → running → succeeded | flagged | failed | cancelled; queued → cancelled.
enum class JobState { queued, running, succeeded, flagged, failed, cancelled };
// pending → running → succeeded | failed | skipped | cancelled (a retried step stays running).
enum class StepState { pending, running, succeeded, failed, skipped, cancelled };

std::string_view to_string(JobState s);
std::string_view to_string(StepState s);
std::optional<JobState> job_state_from(std::string_view s);
std::optional<StepState> step_state_from(std::string_view s);
bool is_terminal(JobState s);

struct StepRecord {
  std::string name;
  StepState state = StepState::pending;
  int attempt = 0;  // attempts started so far
  std::string started_at, finished_at;  // "" = not yet
  nlohmann::json error;   // null, or {"step","service","message","status"?,"attempts"}
  nlohmann::json output;  // null, or the service's response for this step
};

struct JobRecord {
  std::string id;
  std::optional<std::string> idempotency_key;
  JobState state = JobState::queued;
  bool cancel_requested = false;
  nlohmann::json request;
  nlohmann::json result;  // null until finished
  nlohmann::json error;   // null unless failed
  std::string created_at, updated_at, started_at, finished_at;
};

// One server-sent event: a job's state or a step's state changed. seq is global and increasing.
struct JobEvent {
  std::int64_t seq = 0;
  std::string type;  // "job" or "step"
  nlohmann::json data;
  std::string at;
};

}  // namespace seampath::orchestrator
