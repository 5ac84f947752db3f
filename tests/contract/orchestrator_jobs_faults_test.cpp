// Durability and faults of the orchestrator's jobs (issue 7 point 2) against fake services:
// retries with backoff, a service that stays down, cancellation, the bounded queue (429), and
// a SIGKILL mid-job followed by a restart on the same data directory.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "orchestrator_jobs_fixture.hpp"

namespace seampath::contract {
namespace {

// A loopback port that nothing listens on (bound, read back, closed).
std::string dead_url() {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return "http://127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
}

TEST_F(OrchestratorJobs, ServiceFailingTwiceIsRetriedAndTheJobSucceeds) {
  cell_.registration.fail_first = 2;
  start();
  auto j = wait_final(submit_ok(job_request()));
  EXPECT_EQ(j["state"], "succeeded") << j.dump(2);
  EXPECT_EQ(step(j, "verify")["attempt"], 3);
  EXPECT_FALSE(step(j, "verify").contains("error"));
  EXPECT_EQ(cell_.registration.calls("/v1/verify"), 3);
}

TEST_F(OrchestratorJobs, ServiceThatStaysDownFailsTheJobNamingStepAndService) {
  start({}, dead_url());
  auto j = wait_final(submit_ok(job_request()));
  ASSERT_EQ(j["state"], "failed") << j.dump(2);
  EXPECT_EQ(j["error"]["step"], "verify");
  EXPECT_EQ(j["error"]["service"], "registration");
  EXPECT_EQ(j["error"]["attempts"], 3);
  EXPECT_NE(j["error"]["detail"].get<std::string>().find("registration service"), std::string::npos);
  EXPECT_EQ(step(j, "verify")["state"], "failed");
  EXPECT_EQ(step(j, "export")["state"], "skipped");
  EXPECT_EQ(step(j, "scan_0")["state"], "succeeded");
}

TEST_F(OrchestratorJobs, ClientErrorOfAServiceIsNotRetried) {
  cell_.cad.fail_first = 5;
  cell_.cad.fail_status = 422;
  start();
  auto j = wait_final(submit_ok(job_request()));
  ASSERT_EQ(j["state"], "failed");
  EXPECT_EQ(j["error"]["step"], "load_mesh");
  EXPECT_EQ(j["error"]["service"], "cad");
  EXPECT_EQ(j["error"]["status"], 422);
  EXPECT_EQ(j["error"]["attempts"], 1);
  EXPECT_EQ(cell_.cad.calls("/v1/meshes"), 1);
}

TEST_F(OrchestratorJobs, CloudScansUseTheRequestedView) {
  start();
  auto request = job_request();
  request["scans"] = {{{"cloud", request["cad"]["artifact"]}, {"units", "mm"}}};
  request["view"] = {{"eye", {0, 0, 500}}, {"target", {0, 0, 0}}};
  auto j = wait_final(submit_ok(request));
  EXPECT_EQ(j["state"], "succeeded");
  const auto visible = cell_.cad.last("/v1/meshes/{id}/visible");
  EXPECT_TRUE(matches_schema(visible.dump(), "cad-visible-request.schema.json"));
  EXPECT_NEAR(visible["view"]["perspective"]["pose"]["position"][2].get<double>(), 500, 1e-9);
  EXPECT_FALSE(visible.contains("second_centre"));
  EXPECT_EQ(cell_.scan.last("/v1/scans/cloud")["units"], "mm");
}

TEST_F(OrchestratorJobs, CancelStopsARunningJobAndAQueuedOne) {
  cell_.registration.delay_ms = 800;
  start({"--job-workers", "1"});
  const std::string running = submit_ok(job_request());
  wait_step_running(running, "verify");
  const std::string queued = submit_ok(job_request());
  auto c = call(http::Method::post, "/v1/jobs/" + queued + "/cancel");
  ASSERT_EQ(c.status, 202u) << c.body;
  EXPECT_EQ(nlohmann::json::parse(c.body)["state"], "cancelled");  // queued: at once
  c = call(http::Method::post, "/v1/jobs/" + running + "/cancel");
  ASSERT_EQ(c.status, 202u) << c.body;
  EXPECT_TRUE(job(running)["cancel_requested"]);
  auto j = wait_final(running);
  EXPECT_EQ(j["state"], "cancelled");
  EXPECT_EQ(step(j, "export")["state"], "cancelled");
  EXPECT_EQ(cell_.exporter.calls("/v1/programs"), 0);
  EXPECT_TRUE(is_problem(call(http::Method::post, "/v1/jobs/" + running + "/cancel"), 409));
  EXPECT_EQ(job(queued)["state"], "cancelled");
}

TEST_F(OrchestratorJobs, FullQueueAnswers429WithRetryAfter) {
  cell_.registration.delay_ms = 1500;
  start({"--job-workers", "1", "--job-queue", "1"});
  const auto request = job_request();
  const std::string first = submit_ok(request);
  wait_step_running(first, "verify");
  const std::string second = submit_ok(request);
  auto full = submit(request);
  ASSERT_TRUE(is_problem(full, 429));
  EXPECT_TRUE(full.headers.get("retry-after"));
  // An idempotent repeat of a stored job is still answered: it adds no work.
  http::Headers key;
  key.set("idempotency-key", "k");
  cell_.registration.delay_ms = 0;
  wait_final(first);
  wait_final(second);
  EXPECT_EQ(submit(request, key).status, 202u);
}

TEST_F(OrchestratorJobs, SigkillMidJobThenRestartFinishesTheJob) {
  cell_.registration.delay_ms = 4000;
  start();
  const std::string id = submit_ok(job_request());
  wait_step_running(id, "verify");
  const int cad_calls = cell_.cad.calls("/v1/meshes");
  kill_hard();
  cell_.registration.delay_ms = 0;
  start();
  auto j = wait_final(id);
  EXPECT_EQ(j["state"], "succeeded") << j.dump(2);
  // Resumed from its last completed step: the CAD and scan steps did not run again.
  EXPECT_EQ(cell_.cad.calls("/v1/meshes"), cad_calls);
  EXPECT_EQ(cell_.scan.calls("/v1/scans/decode"), 1);
  EXPECT_EQ(step(j, "verify")["attempt"], 2);
  EXPECT_EQ(nlohmann::json::parse(get("/v1/jobs").body)["jobs"].size(), 1u);
}

TEST_F(OrchestratorJobs, SigtermDuringALongServiceCallExitsPromptlyAndTheJobResumes) {
  cell_.registration.delay_ms = 8000;
  start();
  const std::string id = submit_ok(job_request());
  wait_step_running(id, "verify");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(orch_->stop(std::chrono::seconds(15)), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(7));  // not the 8 s call
  cell_.registration.delay_ms = 0;
  start();
  EXPECT_EQ(wait_final(id)["state"], "succeeded");
}

TEST_F(OrchestratorJobs, SigkillWithQueuedJobsLosesNone) {
  cell_.registration.delay_ms = 300;
  start({"--job-workers", "1"});
  std::vector<std::string> ids;
  const auto request = job_request();
  for (int i = 0; i < 4; ++i) ids.push_back(submit_ok(request));
  wait_step_running(ids[0], "verify");
  kill_hard();
  cell_.registration.delay_ms = 0;
  start({"--job-workers", "2"});
  for (const auto& id : ids) EXPECT_EQ(wait_final(id)["state"], "succeeded") << id;
}

}  // namespace
}  // namespace seampath::contract
