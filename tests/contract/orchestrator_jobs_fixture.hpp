#pragma once
// The orchestrator binary wired to a FakeCell, with helpers to upload artifacts, submit jobs
// and wait for states. Restartable on the same data directory (the durability tests).
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <thread>

#include "contract_helpers.hpp"
#include "orchestrator_jobs_fakes.hpp"

namespace seampath::contract {

class OrchestratorJobs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("seampath-contract-jobs-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override {
    orch_.reset();
    std::filesystem::remove_all(dir_);
  }
  void start(const std::vector<std::string>& extra = {}, std::string registration_url = "") {
    std::vector<std::string> args = {"--data-dir", dir_.string(), "--access-log", "false",
                                     "--cad-url", cell_.cad.url(), "--scan-url", cell_.scan.url(),
                                     "--registration-url", registration_url.empty() ? cell_.registration.url() : registration_url,
                                     "--export-url", cell_.exporter.url(),
                                     "--retry-backoff-ms", "20", "--step-attempts", "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    orch_ = std::make_unique<ServiceProcess>(service_binary("orchestrator"), args);
  }
  void kill_hard() {
    ::kill(orch_->pid(), SIGKILL);
    int status = 0;
    ::waitpid(orch_->pid(), &status, 0);
    orch_.reset();  // its stop() finds the process gone
  }

  http::ClientResponse call(http::Method m, const std::string& target, const std::string& body = {},
                            http::Headers h = {}) {
    if (!token_.empty() && !h.get("authorization")) h.set("authorization", "Bearer " + token_);
    if (!body.empty() && !h.get("content-type")) h.set("content-type", "application/json");
    auto r = client_for(*orch_).request(m, target, body, h);
    EXPECT_TRUE(r) << r.error();
    return r ? *r : http::ClientResponse{};
  }
  http::ClientResponse get(const std::string& target) { return call(http::Method::get, target); }
  http::ClientResponse submit(const nlohmann::json& job, http::Headers h = {}) {
    return call(http::Method::post, "/v1/jobs", job.dump(), std::move(h));
  }
  std::string upload(const std::string& bytes, const std::string& type) {
    auto r = call(http::Method::post, "/v1/artifacts", bytes, [&] {
      http::Headers h;
      h.set("content-type", type);
      return h;
    }());
    EXPECT_EQ(r.status, 201u) << r.body;
    return r.status == 201 ? nlohmann::json::parse(r.body)["id"].get<std::string>() : "";
  }

  static nlohmann::json calibration() {
    return {{"Ds", 100}, {"Dp", 400}, {"W", 2}, {"P", 0.001}, {"v0", 512}, {"h0", 640}, {"width", 1280},
            {"height", 1024}, {"n_min", -30}, {"n_max", 30}, {"depth_range_mm", {250, 450}}};
  }
  static nlohmann::json identity_pose() { return {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}; }
  // A job over freshly uploaded CAD and image artifacts, two picks.
  nlohmann::json job_request() {
    const std::string cad = upload("solid tee\nendsolid\n", "model/stl");
    const std::string image = upload(std::string("\x89PNG fake image ") + std::to_string(++uploads_), "image/png");
    return {{"cad", {{"artifact", cad}, {"units", "mm"}}},
            {"path", {{"rays", {{{"origin", {0, 0, 300}}, {"direction", {0, 0, -1}}},
                                {{"origin", {10, 0, 300}}, {"direction", {0, 0, -1}}}}}}},
            {"scans", {{{"image", image}, {"calibration", calibration()},
                        {"robot_pose", {{"position", {0, 0, 500}}, {"quaternion", {0, 0, 1, 0}}}},
                        {"hand_eye", identity_pose()}}}},
            {"thresholds", {{"global_rmse_mm", 0.5}, {"local_rmse_mm", 0.5}}},
            {"export", {{"formats", {"rapid", "krl", "xml", "json"}}, {"settings", {{"program", "tee"}}}}}};
  }
  std::string submit_ok(const nlohmann::json& job) {
    auto r = submit(job);
    EXPECT_EQ(r.status, 202u) << r.body;
    EXPECT_TRUE(matches_schema(r.body, "job-accepted.schema.json"));
    return r.status == 202 ? nlohmann::json::parse(r.body)["id"].get<std::string>() : "";
  }
  nlohmann::json job(const std::string& id) {
    auto r = get("/v1/jobs/" + id);
    EXPECT_EQ(r.status, 200u) << r.body;
    EXPECT_TRUE(matches_schema(r.body, "job.schema.json"));
    return nlohmann::json::parse(r.body, nullptr, false);
  }
  // Polls until `done(job)` or the timeout; returns the last job seen.
  template <class Pred>
  nlohmann::json wait_for(const std::string& id, Pred done, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    nlohmann::json j;
    while (std::chrono::steady_clock::now() < deadline) {
      j = job(id);
      if (j.is_discarded() || done(j)) return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "timed out waiting on job " << id << ": " << j.dump();
    return j;
  }
  nlohmann::json wait_final(const std::string& id) {
    return wait_for(id, [](const nlohmann::json& j) {
      const std::string s = j["state"];
      return s != "queued" && s != "running";
    });
  }
  static nlohmann::json step(const nlohmann::json& job, const std::string& name) {
    for (const auto& s : job["steps"]) {
      if (s["name"] == name) return s;
    }
    return nullptr;
  }
  nlohmann::json wait_step_running(const std::string& id, const std::string& name) {
    return wait_for(id, [&](const nlohmann::json& j) { return step(j, name)["state"] == "running"; });
  }

  FakeCell cell_;
  std::filesystem::path dir_;
  std::unique_ptr<ServiceProcess> orch_;
  std::string token_;
  int uploads_ = 0;
};

}  // namespace seampath::contract
