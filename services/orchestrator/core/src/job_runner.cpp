#include "seampath/orchestrator/job_runner.hpp"

#include <spdlog/spdlog.h>

namespace seampath::orchestrator {

JobRunner::JobRunner(JobStore& store, JobEngine& engine, RunnerConfig config)
    : store_(store), engine_(engine), config_(config) {}

JobRunner::~JobRunner() { stop(); }

StoreResult<std::size_t> JobRunner::start() {
  auto unfinished = store_.unfinished();
  if (!unfinished) return tl::make_unexpected(unfinished.error());
  {
    std::lock_guard lock(mutex_);
    for (auto& id : *unfinished) queue_.push_back(std::move(id));
  }
  if (!unfinished->empty()) spdlog::info("resuming {} unfinished job(s)", unfinished->size());
  {
    std::lock_guard lock(mutex_);
    live_ = std::max(1u, config_.workers);
  }
  for (unsigned i = 0; i < std::max(1u, config_.workers); ++i) {
    threads_.emplace_back([this] {
      work();
      std::lock_guard lock(mutex_);
      --live_;
      exited_.notify_all();
    });
  }
  return unfinished->size();
}

tl::expected<CreatedJob, SubmitFailure> JobRunner::submit(const NewJob& job) {
  std::lock_guard lock(mutex_);  // held across create, so two submitters cannot overfill the queue
  if (job.idempotency_key) {  // a repeat is answered even when the queue is full: it adds no work
    auto existing = store_.find_by_key(*job.idempotency_key);
    if (!existing) return tl::make_unexpected(SubmitFailure{SubmitError::store, existing.error()});
    if (*existing) return CreatedJob{std::move(**existing), false};
  }
  if (queue_.size() >= config_.max_queue) {
    return tl::make_unexpected(SubmitFailure{SubmitError::queue_full, "the job queue is full"});
  }
  auto created = store_.create(job);
  if (!created) return tl::make_unexpected(SubmitFailure{SubmitError::store, created.error()});
  if (created->created) {
    queue_.push_back(job.id);
    wake_.notify_one();
  }
  return std::move(*created);
}

CancelOutcome JobRunner::cancel(const std::string& id) {
  auto state = store_.request_cancel(id);
  if (!state) return CancelOutcome::store_error;
  if (!*state) return CancelOutcome::not_found;
  if (is_terminal(**state)) return CancelOutcome::already_final;
  std::lock_guard lock(mutex_);
  if (auto it = running_.find(id); it != running_.end()) {
    it->second->cancel();
    return CancelOutcome::requested;
  }
  // Not on a worker: queued, or finished since the state above was read (a worker writes the
  // final state before it leaves running_). Read again under the lock, then cancel a queued
  // job now; the worker that pops it finds it final.
  auto job = store_.get(id);
  if (!job || !*job) return CancelOutcome::store_error;
  if (is_terminal((*job)->state)) return CancelOutcome::already_final;
  if (auto ok = store_.set_state(id, JobState::cancelled); !ok) return CancelOutcome::store_error;
  auto steps = store_.steps(id);
  if (steps) {
    for (auto& s : *steps) {
      if (s.state != StepState::pending) continue;
      s.state = StepState::cancelled;
      (void)store_.save_step(id, s);
    }
  }
  return CancelOutcome::cancelled;
}

void JobRunner::stop() { stop_for(std::chrono::milliseconds::max()); }

bool JobRunner::stop_for(std::chrono::milliseconds grace) {
  std::unique_lock lock(mutex_);
  stopping_ = true;
  for (auto& [id, control] : running_) control->shutdown();
  wake_.notify_all();
  auto done = [this] { return live_ == 0; };
  if (grace == std::chrono::milliseconds::max()) exited_.wait(lock, done);
  else if (!exited_.wait_for(lock, grace, done)) return false;
  lock.unlock();
  for (auto& t : threads_) t.join();
  threads_.clear();
  return true;
}

std::size_t JobRunner::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void JobRunner::work() {
  for (;;) {
    std::string id;
    auto control = std::make_shared<JobControl>();
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      id = std::move(queue_.front());
      queue_.pop_front();
      running_[id] = control;
    }
    try {
      engine_.run(id, *control);
    } catch (const std::exception& e) {  // a bug must not take the worker down with the job
      spdlog::error("job {}: {}", id, e.what());
      (void)store_.set_state(id, JobState::failed, nullptr,
                             {{"step", "orchestrator"}, {"service", "orchestrator"}, {"message", "internal error"},
                              {"detail", "internal error"}});
    }
    std::lock_guard lock(mutex_);
    running_.erase(id);
  }
}

}  // namespace seampath::orchestrator
