#include "seampath/orchestrator/job_engine.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "seampath/orchestrator/job_result.hpp"
#include "seampath/orchestrator/timestamp.hpp"

namespace seampath::orchestrator {
namespace {

nlohmann::json failure_json(std::string_view step, const StepFailure& f, int attempts) {
  nlohmann::json e = {{"step", step},
                      {"service", f.service},
                      {"message", f.message},
                      {"attempts", attempts},
                      {"retryable", f.retryable}};
  if (f.status) e["status"] = f.status;
  return e;
}

std::chrono::milliseconds backoff(const RetryPolicy& p, int failed_attempts) {
  double ms = static_cast<double>(p.initial_backoff.count());
  for (int i = 1; i < failed_attempts; ++i) ms *= p.factor;
  return std::min(p.max_backoff, std::chrono::milliseconds(static_cast<long long>(ms)));
}

enum class StepEnd { done, failed, cancelled, interrupted, store_error };

}  // namespace

void JobControl::cancel() {
  cancelled_ = true;
  wake();
}
void JobControl::shutdown() {
  shutdown_ = true;
  wake();
}
void JobControl::wake() {
  std::lock_guard lock(mutex_);  // pairs with the wait's predicate check
  cv_.notify_all();
}
bool JobControl::sleep_for(std::chrono::milliseconds d) {
  std::unique_lock lock(mutex_);
  return !cv_.wait_for(lock, d, [this] { return stopping(); });
}

std::string_view service_of(std::string_view step) {
  if (step == "load_mesh" || step == "path" || step == "visible" || step == "load_scan_mesh") return "cad";
  if (step == "merge" || scan_index(step) >= 0) return "scan";
  if (step == "verify") return "registration";
  if (step == "export") return "export";
  return "orchestrator";
}

std::optional<JobState> JobEngine::run(const std::string& id, JobControl& control) {
  auto job = store_.get(id);
  if (!job || !*job) {
    spdlog::error("job {}: cannot load: {}", id, job ? "not found" : job.error());
    return std::nullopt;
  }
  if (is_terminal((*job)->state)) return (*job)->state;
  const nlohmann::json& request = (*job)->request;
  auto steps = store_.steps(id);
  if (!steps) return std::nullopt;

  auto finish = [&](JobState state, const nlohmann::json& result, const nlohmann::json& error) -> std::optional<JobState> {
    for (auto& s : *steps) {  // what never ran says so
      if (state == JobState::cancelled && (s.state == StepState::pending || s.state == StepState::running)) {
        s.state = StepState::cancelled;
        if (!store_.save_step(id, s)) return std::nullopt;
      }
    }
    if (!store_.set_state(id, state, result, error)) return std::nullopt;
    spdlog::info("job {}: {}", id, to_string(state));
    return state;
  };
  if ((*job)->cancel_requested || control.cancelled()) return finish(JobState::cancelled, nullptr, nullptr);
  if ((*job)->state != JobState::running && !store_.set_state(id, JobState::running)) return std::nullopt;

  StepOutputs outputs;
  for (auto& step : *steps) {
    if (step.state == StepState::succeeded) {  // done before a restart: continue from its output
      outputs[step.name] = step.output;
      continue;
    }
    if (step.state == StepState::skipped) continue;
    if (control.cancelled()) return finish(JobState::cancelled, nullptr, nullptr);
    if (control.stopping()) return std::nullopt;
    if (!should_run(step.name, outputs)) {
      step.state = StepState::skipped;
      if (!store_.save_step(id, step)) return std::nullopt;
      continue;
    }
    StepEnd end = StepEnd::failed;
    StepFailure last;
    for (;;) {
      ++step.attempt;
      step.state = StepState::running;
      if (step.started_at.empty()) step.started_at = utc_now_iso8601();
      if (!store_.save_step(id, step)) return std::nullopt;
      StepContext ctx{id, request, outputs};
      StepOutcome outcome = executor_.run(step.name, ctx);
      if (outcome) {
        step.state = StepState::succeeded;
        step.finished_at = utc_now_iso8601();
        step.error = nullptr;
        step.output = std::move(*outcome);
        if (!store_.save_step(id, step)) return std::nullopt;
        outputs[step.name] = step.output;
        end = StepEnd::done;
        break;
      }
      last = outcome.error();
      step.error = failure_json(step.name, last, step.attempt);
      const bool again = last.retryable && step.attempt < policy_.max_attempts;
      spdlog::warn("job {}: step {} attempt {} failed ({}): {}", id, step.name, step.attempt,
                   again ? "retrying" : "giving up", last.message);
      if (!again) {
        end = StepEnd::failed;
        break;
      }
      if (!store_.save_step(id, step)) return std::nullopt;  // running, with the last error
      if (!control.sleep_for(backoff(policy_, step.attempt))) {
        end = control.cancelled() ? StepEnd::cancelled : StepEnd::interrupted;
        break;
      }
    }
    if (end == StepEnd::interrupted) return std::nullopt;
    if (end == StepEnd::cancelled) return finish(JobState::cancelled, nullptr, nullptr);
    if (end == StepEnd::failed) {
      step.state = StepState::failed;
      step.finished_at = utc_now_iso8601();
      if (!store_.save_step(id, step)) return std::nullopt;
      nlohmann::json error = step.error;
      error["detail"] = "step '" + step.name + "' (" + last.service + " service) failed after " +
                        std::to_string(step.attempt) + (step.attempt == 1 ? " attempt: " : " attempts: ") + last.message;
      for (auto& rest : *steps) {
        if (rest.state == StepState::pending) {
          rest.state = StepState::skipped;
          if (!store_.save_step(id, rest)) return std::nullopt;
        }
      }
      return finish(JobState::failed, nullptr, error);
    }
  }
  auto result = assemble_result(request, outputs);
  if (!result) {
    return finish(JobState::failed, nullptr, {{"step", "result"}, {"service", "orchestrator"},
                                              {"message", result.error()}, {"detail", result.error()}});
  }
  const JobState state = result->value("verdict", "proceed") == "proceed" ? JobState::succeeded : JobState::flagged;
  return finish(state, *result, nullptr);
}

}  // namespace seampath::orchestrator
