#pragma once
// Runs one job's steps in order against a StepExecutor (issue 7 point 2): each step's output is
// stored before the next starts, so a resumed job continues after its last completed step;
// connection errors, timeouts and 5xx are retried with exponential backoff up to a limit, 4xx
// are not; cancellation is honoured between steps and during backoff waits. The engine knows
// no HTTP: the executor does the calls, and tests drive the engine with a fake one.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "seampath/orchestrator/job_plan.hpp"
#include "seampath/orchestrator/job_store.hpp"

namespace seampath::orchestrator {

struct StepFailure {
  bool retryable = false;   // transport error, timeout, 5xx, 429
  std::string service;      // "cad", "scan", "registration", "export"
  std::string message;
  unsigned status = 0;      // HTTP status, 0 for a transport error
};
using StepOutcome = tl::expected<nlohmann::json, StepFailure>;

struct StepContext {
  const std::string& job_id;
  const nlohmann::json& request;
  const StepOutputs& outputs;  // of the steps before this one
};

class StepExecutor {
 public:
  virtual ~StepExecutor() = default;
  virtual StepOutcome run(std::string_view step, const StepContext& ctx) = 0;
};

struct RetryPolicy {
  int max_attempts = 4;  // per step, the first included
  std::chrono::milliseconds initial_backoff{250};
  double factor = 2.0;
  std::chrono::milliseconds max_backoff{5'000};
};

// Cancellation and shutdown of one running job; both wake a backoff wait at once.
class JobControl {
 public:
  void cancel();
  void shutdown();
  bool cancelled() const { return cancelled_; }
  bool stopping() const { return cancelled_ || shutdown_; }
  // Waits up to `d`; false when woken by cancel() or shutdown().
  bool sleep_for(std::chrono::milliseconds d);

 private:
  void wake();
  std::atomic<bool> cancelled_{false}, shutdown_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
};

class JobEngine {
 public:
  JobEngine(JobStore& store, StepExecutor& executor, RetryPolicy policy = {})
      : store_(store), executor_(executor), policy_(policy) {}

  // Runs the job to a final state and returns it; nullopt when shutdown() interrupted it (it
  // stays running in the store and is resumed at the next start) or the store failed.
  std::optional<JobState> run(const std::string& id, JobControl& control);

 private:
  JobStore& store_;
  StepExecutor& executor_;
  RetryPolicy policy_;
};

// "cad" for load_mesh, "scan" for scan_0, … : which service a step calls, for error messages.
std::string_view service_of(std::string_view step);

}  // namespace seampath::orchestrator
