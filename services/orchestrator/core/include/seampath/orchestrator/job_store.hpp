#pragma once
// Durable job state (issue 7 point 2): jobs, their steps and their events in SQLite (WAL), in
// the same seampath.db as the artifact catalog. Every state change is one transaction that
// also appends an event, so the event stream and the state never disagree, and a restarted
// orchestrator finds each job exactly where it stopped.
//
// Thread safety: every method may be called concurrently (one connection behind a mutex).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/orchestrator/job_model.hpp"

namespace seampath::orchestrator {

template <class T>
using StoreResult = tl::expected<T, std::string>;

struct NewJob {
  std::string id;
  std::optional<std::string> idempotency_key;
  nlohmann::json request;
  std::vector<std::string> steps;  // the plan, in order
};

struct CreatedJob {
  JobRecord job;
  bool created = true;  // false: the idempotency key named an existing job, which is returned
};

struct JobFilter {
  std::optional<JobState> state;
  std::string since;        // created_at >= since (ISO-8601 UTC, as stored); "" = any
  std::int64_t before = 0;  // the paging cursor: jobs older than this position; 0 = newest
  int limit = 50;
};

struct JobPage {
  std::vector<JobRecord> jobs;  // newest first
  std::int64_t next_cursor = 0;  // 0: no more
};

class JobStore {
 public:
  static StoreResult<std::unique_ptr<JobStore>> open(const std::filesystem::path& db_file);
  ~JobStore();

  StoreResult<CreatedJob> create(const NewJob& job);
  StoreResult<std::optional<JobRecord>> get(const std::string& id);
  StoreResult<std::optional<JobRecord>> find_by_key(const std::string& idempotency_key);
  StoreResult<std::vector<StepRecord>> steps(const std::string& id);
  StoreResult<JobPage> list(const JobFilter& filter);
  // Jobs queued or running, oldest first: what a restart must resume.
  StoreResult<std::vector<std::string>> unfinished();

  // Sets the state (and started_at / finished_at on entering running / a final state).
  StoreResult<void> set_state(const std::string& id, JobState state, const nlohmann::json& result = nullptr,
                              const nlohmann::json& error = nullptr);
  StoreResult<void> save_step(const std::string& id, const StepRecord& step);
  // Marks the job for cancellation; returns its state at that moment (nullopt: no such job).
  StoreResult<std::optional<JobState>> request_cancel(const std::string& id);

  StoreResult<std::vector<JobEvent>> events_after(const std::string& id, std::int64_t seq);
  // Blocks until some job changed after `version` (see version()) or the deadline passed.
  std::uint64_t version() const;
  void wait_for_change(std::uint64_t version, std::chrono::steady_clock::time_point deadline) const;

 private:
  struct Impl;
  explicit JobStore(std::unique_ptr<Impl> impl);
  void notify();
  std::unique_ptr<Impl> impl_;
  mutable std::mutex change_mutex_;
  mutable std::condition_variable changed_;
  std::uint64_t version_ = 0;
};

}  // namespace seampath::orchestrator
