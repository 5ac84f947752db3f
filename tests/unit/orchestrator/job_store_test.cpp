// The job store (idempotency keys, paging, cancel flags, events) and the runner's bounded
// queue, on a real SQLite file.
#include "seampath/orchestrator/job_store.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "job_fixtures.hpp"
#include "seampath/orchestrator/job_plan.hpp"
#include "seampath/orchestrator/job_runner.hpp"
#include "temp_dir.hpp"

namespace seampath::orchestrator {
namespace {

using seampath::testing::TempDir;

std::string job_id(int n) {
  std::string id = std::to_string(n);
  return std::string(32 - id.size(), '0') + id;
}

TEST(JobStore, IdempotencyKeyReturnsTheFirstJob) {
  TempDir dir;
  auto store = std::move(*JobStore::open(dir.path() / "seampath.db"));
  const auto request = test::job_request();
  auto first = store->create({job_id(1), "key-1", request, plan_steps(request)});
  ASSERT_TRUE(first) << first.error();
  EXPECT_TRUE(first->created);
  auto again = store->create({job_id(2), "key-1", request, plan_steps(request)});
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->created);
  EXPECT_EQ(again->job.id, job_id(1));
  EXPECT_FALSE(*store->get(job_id(2)));
  EXPECT_EQ(store->steps(job_id(1))->size(), 6u);
}

TEST(JobStore, ListsNewestFirstWithFiltersAndCursor) {
  TempDir dir;
  auto store = std::move(*JobStore::open(dir.path() / "seampath.db"));
  for (int i = 1; i <= 5; ++i) ASSERT_TRUE(store->create({job_id(i), std::nullopt, test::job_request(), {}}));
  ASSERT_TRUE(store->set_state(job_id(2), JobState::failed));
  JobFilter f;
  f.limit = 2;
  auto page = *store->list(f);
  ASSERT_EQ(page.jobs.size(), 2u);
  EXPECT_EQ(page.jobs[0].id, job_id(5));
  ASSERT_NE(page.next_cursor, 0);
  f.before = page.next_cursor;
  page = *store->list(f);
  EXPECT_EQ(page.jobs[0].id, job_id(3));
  f.before = page.next_cursor;
  page = *store->list(f);
  ASSERT_EQ(page.jobs.size(), 1u);
  EXPECT_EQ(page.next_cursor, 0);
  JobFilter failed;
  failed.state = JobState::failed;
  EXPECT_EQ(store->list(failed)->jobs.size(), 1u);
  JobFilter future;
  future.since = "2999-01-01T00:00:00.000Z";
  EXPECT_TRUE(store->list(future)->jobs.empty());
}

TEST(JobStore, SurvivesReopening) {
  TempDir dir;
  {
    auto store = std::move(*JobStore::open(dir.path() / "seampath.db"));
    ASSERT_TRUE(store->create({job_id(1), std::nullopt, test::job_request(), {"a", "b"}}));
    StepRecord a{"a", StepState::succeeded, 1, "t0", "t1", nullptr, {{"cloud", "x"}}};
    ASSERT_TRUE(store->save_step(job_id(1), a));
    ASSERT_TRUE(store->set_state(job_id(1), JobState::running));
  }
  auto store = std::move(*JobStore::open(dir.path() / "seampath.db"));
  EXPECT_EQ(*store->unfinished(), std::vector<std::string>{job_id(1)});
  auto steps = *store->steps(job_id(1));
  EXPECT_EQ(steps[0].output["cloud"], "x");
  EXPECT_EQ(steps[1].state, StepState::pending);
}

// An executor whose steps wait until released, so that jobs stay on their workers.
class GatedExecutor final : public StepExecutor {
 public:
  StepOutcome run(std::string_view step, const StepContext&) override {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return open_; });
    return test::canned_output(step);
  }
  void open() {
    {
      std::lock_guard lock(mutex_);
      open_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
};

TEST(JobRunner, FullQueueRefusesAndQueuedJobsCancelAtOnce) {
  TempDir dir;
  auto store = std::move(*JobStore::open(dir.path() / "seampath.db"));
  GatedExecutor gate;
  JobEngine engine(*store, gate);
  JobRunner runner(*store, engine, {1, 1});
  ASSERT_TRUE(runner.start());
  const auto request = test::job_request();
  ASSERT_TRUE(runner.submit({job_id(1), std::nullopt, request, plan_steps(request)}));
  while (runner.queued() != 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // on the worker
  ASSERT_TRUE(runner.submit({job_id(2), std::nullopt, request, plan_steps(request)}));
  auto full = runner.submit({job_id(3), std::nullopt, request, plan_steps(request)});
  ASSERT_FALSE(full);
  EXPECT_EQ(full.error().kind, SubmitError::queue_full);
  EXPECT_FALSE(*store->get(job_id(3)));
  EXPECT_EQ(runner.cancel(job_id(2)), CancelOutcome::cancelled);
  EXPECT_EQ((**store->get(job_id(2))).state, JobState::cancelled);
  EXPECT_EQ(runner.cancel(job_id(9)), CancelOutcome::not_found);
  gate.open();
  for (int i = 0; i < 2000 && (**store->get(job_id(1))).state != JobState::succeeded; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ((**store->get(job_id(1))).state, JobState::succeeded);
  EXPECT_EQ(runner.cancel(job_id(1)), CancelOutcome::already_final);
  runner.stop();
  EXPECT_EQ((**store->get(job_id(2))).state, JobState::cancelled);  // the worker skipped it
}

}  // namespace
}  // namespace seampath::orchestrator
