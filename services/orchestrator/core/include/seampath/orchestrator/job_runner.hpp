#pragma once
// A bounded pool of job workers over a bounded queue (issue 7 point 2). submit() creates the
// job and queues it only while the queue has room, so a full queue is answered (429) before
// anything is stored; jobs found unfinished at start() are queued first, beyond the bound,
// because none may be lost.
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "seampath/orchestrator/job_engine.hpp"

namespace seampath::orchestrator {

struct RunnerConfig {
  unsigned workers = 2;
  std::size_t max_queue = 64;  // jobs waiting for a worker
};

enum class SubmitError { queue_full, store };
struct SubmitFailure {
  SubmitError kind;
  std::string message;
};

enum class CancelOutcome { cancelled, requested, already_final, not_found, store_error };

class JobRunner {
 public:
  JobRunner(JobStore& store, JobEngine& engine, RunnerConfig config);
  ~JobRunner();  // stop()
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  // Queues the unfinished jobs of the store and starts the workers.
  StoreResult<std::size_t> start();
  // Creates the job (or finds it by its idempotency key, which is not queued again).
  tl::expected<CreatedJob, SubmitFailure> submit(const NewJob& job);
  // A queued job is cancelled at once; a running one at its next step boundary or backoff wait.
  CancelOutcome cancel(const std::string& id);
  // Interrupts backoff waits, lets running steps finish, joins the workers. Running jobs stay
  // running in the store and are resumed by the next start().
  void stop();
  // stop(), but gives up waiting after `grace` and returns false while a worker is still inside
  // a service call; the caller may then exit without joining, since all state is in the store.
  bool stop_for(std::chrono::milliseconds grace);

  std::size_t queued() const;

 private:
  void work();

  JobStore& store_;
  JobEngine& engine_;
  RunnerConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::string> queue_;
  std::map<std::string, std::shared_ptr<JobControl>> running_;
  bool stopping_ = false;
  unsigned live_ = 0;  // workers not yet returned
  std::condition_variable exited_;
  std::vector<std::thread> threads_;
};

}  // namespace seampath::orchestrator
