// The job engine against a fake executor: step order, result, retries, failures, flagged
// verdicts, resume after a restart and cancellation (issue 7 points 1–2).
#include "seampath/orchestrator/job_engine.hpp"

#include <gtest/gtest.h>

#include "job_fixtures.hpp"
#include "seampath/orchestrator/job_plan.hpp"
#include "temp_dir.hpp"

namespace seampath::orchestrator {
namespace {

using seampath::testing::TempDir;
using test::FakeExecutor;
using test::job_request;

class JobEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = JobStore::open(dir_.path() / "seampath.db");
    ASSERT_TRUE(opened) << opened.error();
    store_ = std::move(*opened);
  }
  std::string submit(const nlohmann::json& request, const std::string& id = std::string(32, '0')) {
    auto created = store_->create({id, std::nullopt, request, plan_steps(request)});
    EXPECT_TRUE(created) << created.error();
    return id;
  }
  std::optional<JobState> run(const std::string& id) {
    JobEngine engine(*store_, fake_, policy_);
    return engine.run(id, control_);
  }
  StepRecord step(const std::string& id, const std::string& name) {
    const auto steps = *store_->steps(id);  // a named copy: the expected is a temporary
    for (const auto& s : steps) {
      if (s.name == name) return s;
    }
    ADD_FAILURE() << "no step " << name;
    return {};
  }

  TempDir dir_;
  std::unique_ptr<JobStore> store_;
  FakeExecutor fake_;
  JobControl control_;
  RetryPolicy policy_{4, std::chrono::milliseconds(1), 2.0, std::chrono::milliseconds(4)};
};

TEST(JobPlan, StepsFollowTheMethod) {
  EXPECT_EQ(plan_steps(job_request(1)),
            (std::vector<std::string>{"load_mesh", "path", "visible", "scan_0", "verify", "export"}));
  EXPECT_EQ(plan_steps(job_request(2)),
            (std::vector<std::string>{"load_mesh", "path", "visible", "scan_0", "scan_1", "merge", "verify", "export"}));
  EXPECT_EQ(plan_steps(job_request(1, false)),
            (std::vector<std::string>{"scan_0", "load_scan_mesh", "path", "export"}));
  EXPECT_EQ(scan_index("scan_12"), 12);
  EXPECT_EQ(scan_index("scan_"), -1);
  EXPECT_EQ(scan_index("scan_1x"), -1);
  EXPECT_EQ(service_of("verify"), "registration");
  EXPECT_EQ(service_of("scan_0"), "scan");
}

TEST_F(JobEngineTest, RunsEveryStepAndAssemblesTheResult) {
  const std::string id = submit(job_request());
  ASSERT_EQ(run(id), JobState::succeeded);
  auto job = **store_->get(id);
  EXPECT_EQ(job.state, JobState::succeeded);
  EXPECT_FALSE(job.started_at.empty());
  EXPECT_FALSE(job.finished_at.empty());
  const auto& r = job.result;
  EXPECT_EQ(r["verdict"], "proceed");
  EXPECT_EQ(r["global_rmse_mm"], 0.1);
  EXPECT_EQ(r["programs"]["rapid"], "sha256:" + std::string(64, '5'));
  ASSERT_EQ(r["control_points"].size(), 2u);
  const auto& cp = r["control_points"][1];
  EXPECT_EQ(cp["cad"], nlohmann::json({10.0, 0.0, 10.0}));
  EXPECT_EQ(cp["registered"], nlohmann::json({11.0, 0.0, 10.0}));
  EXPECT_NEAR(cp["translated"][2].get<double>(), 10.2, 1e-12);
  EXPECT_EQ(cp["deviation_mm"], 0.2);
  // The approach point moves with T (+1 in x) and the translation (+0.2 in z).
  EXPECT_NEAR(cp["approach"][0].get<double>(), 11.0, 1e-12);
  EXPECT_NEAR(cp["approach"][2].get<double>(), 50.2, 1e-12);
  const auto steps = *store_->steps(id);
  for (const auto& s : steps) {
    EXPECT_EQ(s.state, StepState::succeeded) << s.name;
    EXPECT_EQ(s.attempt, 1) << s.name;
  }
  // Events: queued, running, then per step running + succeeded, then succeeded.
  auto events = *store_->events_after(id, 0);
  EXPECT_EQ(events.size(), 2u + 2u * 6u + 1u);
  EXPECT_EQ(events.back().data["state"], "succeeded");
}

TEST_F(JobEngineTest, RetriesTransientFailuresWithBackoff) {
  fake_.scripts["verify"] = [](int call) -> StepOutcome {
    if (call <= 2) return tl::make_unexpected(StepFailure{true, "registration", "503", 503});
    return test::canned_output("verify");
  };
  const std::string id = submit(job_request());
  EXPECT_EQ(run(id), JobState::succeeded);
  EXPECT_EQ(step(id, "verify").attempt, 3);
  EXPECT_TRUE(step(id, "verify").error.is_null());
}

TEST_F(JobEngineTest, GivesUpAfterTheAttemptLimitNamingStepAndService) {
  fake_.scripts["scan_0"] = [](int) -> StepOutcome {
    return tl::make_unexpected(StepFailure{true, "scan", "scan service unreachable: connection refused", 0});
  };
  const std::string id = submit(job_request());
  EXPECT_EQ(run(id), JobState::failed);
  EXPECT_EQ(fake_.calls("scan_0"), 4);
  auto job = **store_->get(id);
  EXPECT_EQ(job.error["step"], "scan_0");
  EXPECT_EQ(job.error["service"], "scan");
  EXPECT_EQ(job.error["attempts"], 4);
  EXPECT_NE(job.error["detail"].get<std::string>().find("scan service"), std::string::npos);
  EXPECT_EQ(step(id, "scan_0").state, StepState::failed);
  EXPECT_EQ(step(id, "verify").state, StepState::skipped);
  EXPECT_EQ(fake_.calls("verify"), 0);
}

TEST_F(JobEngineTest, DoesNotRetryClientErrors) {
  fake_.scripts["path"] = [](int) -> StepOutcome {
    return tl::make_unexpected(StepFailure{false, "cad", "cad answered 422: ray misses", 422});
  };
  const std::string id = submit(job_request());
  EXPECT_EQ(run(id), JobState::failed);
  EXPECT_EQ(fake_.calls("path"), 1);
  EXPECT_EQ((**store_->get(id)).error["status"], 422);
}

TEST_F(JobEngineTest, FlaggedVerdictExportsNothing) {
  fake_.verdict = "flagged";
  const std::string id = submit(job_request());
  EXPECT_EQ(run(id), JobState::flagged);
  EXPECT_EQ(fake_.calls("export"), 0);
  EXPECT_EQ(step(id, "export").state, StepState::skipped);
  auto job = **store_->get(id);
  EXPECT_EQ(job.result["verdict"], "flagged");
  EXPECT_TRUE(job.result["programs"].empty());
  EXPECT_EQ(job.result["reasons"], nlohmann::json::array({"local_rmse_mm"}));
}

TEST_F(JobEngineTest, ResumesAfterTheLastCompletedStep) {
  const std::string id = submit(job_request());
  // A first run that was interrupted at verify (the orchestrator went down): shutdown during
  // the backoff of a failing verify leaves the job running with the earlier steps stored.
  fake_.scripts["verify"] = [this](int) -> StepOutcome {
    control_.shutdown();
    return tl::make_unexpected(StepFailure{true, "registration", "down", 0});
  };
  EXPECT_EQ(run(id), std::nullopt);
  EXPECT_EQ((**store_->get(id)).state, JobState::running);
  EXPECT_EQ(*store_->unfinished(), std::vector<std::string>{id});

  FakeExecutor second;
  JobControl fresh;
  JobEngine engine(*store_, second, policy_);
  EXPECT_EQ(engine.run(id, fresh), JobState::succeeded);
  for (const char* done : {"load_mesh", "path", "visible", "scan_0"}) EXPECT_EQ(second.calls(done), 0) << done;
  EXPECT_EQ(second.calls("verify"), 1);
  EXPECT_EQ(step(id, "verify").attempt, 2);  // the attempt before the restart counts
}

TEST_F(JobEngineTest, CancelsBetweenSteps) {
  const std::string id = submit(job_request());
  fake_.before = [this](std::string_view step) {
    if (step == "visible") control_.cancel();
  };
  EXPECT_EQ(run(id), JobState::cancelled);
  EXPECT_EQ(step(id, "visible").state, StepState::succeeded);  // the call in flight completes
  EXPECT_EQ(step(id, "scan_0").state, StepState::cancelled);
  EXPECT_EQ(fake_.calls("scan_0"), 0);
}

TEST_F(JobEngineTest, OnlineModePicksOnTheScanAndExports) {
  const std::string id = submit(job_request(1, false));
  EXPECT_EQ(run(id), JobState::succeeded);
  auto job = **store_->get(id);
  EXPECT_EQ(job.result["mode"], "online");
  EXPECT_EQ(job.result["control_points"][0]["deviation_mm"], 0.0);
  EXPECT_EQ(fake_.calls("verify"), 0);
  EXPECT_EQ(fake_.calls("export"), 1);
}

}  // namespace
}  // namespace seampath::orchestrator
