#pragma once
// In-process fake cad, scan, registration and export services for the orchestrator's job
// contract tests: real HTTP servers of common/http on ephemeral ports, with canned answers in
// the services' response shapes, call counters, the last request bodies, and knobs for faults
// (answer 503 the first N times, delay an answer).
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "seampath/http/server.hpp"
#include "seampath/service/json_request.hpp"

namespace seampath::contract {

class FakeService {
 public:
  explicit FakeService(std::string name) : name_(std::move(name)) {}
  ~FakeService() { stop(); }

  // Each route answers `answer(body)` with 200 or 201, after the fault knobs had their say.
  void route(const std::string& pattern, std::function<nlohmann::json(const nlohmann::json&)> answer, unsigned status = 200) {
    router_.add(http::Method::post, pattern, [this, pattern, answer, status](http::Request& req) {
      const auto body = nlohmann::json::parse(req.body, nullptr, false);
      {
        std::lock_guard lock(mutex_);
        ++calls_[pattern];
        last_[pattern] = body;
        last_request_id_[pattern] = req.request_id;
      }
      if (int ms = delay_ms.load()) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
      if (fail_first.load() > 0) {
        --fail_first;
        const int st = fail_status.load();
        http::Response busy = http::json_response(
            static_cast<unsigned>(st), nlohmann::json{{"title", "fake failure"}, {"status", st}, {"detail", "fake failure"}}.dump());
        busy.headers.set("content-type", "application/problem+json");
        return busy;
      }
      return service::json_ok(status, answer(body));
    });
  }
  void start() {
    http::ServerConfig c;
    c.workers = 4;
    c.access_log = false;
    c.drain_timeout = std::chrono::milliseconds(500);
    server_ = std::make_unique<http::Server>(c, router_, metrics_);
    port_ = server_->listen();
    thread_ = std::thread([this] { server_->run(); });
  }
  void stop() {
    if (!server_) return;
    server_->stop();
    thread_.join();
    server_.reset();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int calls(const std::string& pattern) {
    std::lock_guard lock(mutex_);
    return calls_[pattern];
  }
  std::string last_request_id(const std::string& pattern) {
    std::lock_guard lock(mutex_);
    return last_request_id_[pattern];
  }
  nlohmann::json last(const std::string& pattern) {
    std::lock_guard lock(mutex_);
    return last_[pattern];
  }

  std::atomic<int> fail_first{0};  // answer fail_status this many more times
  std::atomic<int> fail_status{503};
  std::atomic<int> delay_ms{0};    // before answering

 private:
  std::string name_;
  http::Router router_;
  http::Metrics metrics_;
  std::unique_ptr<http::Server> server_;
  std::thread thread_;
  std::uint16_t port_ = 0;
  std::mutex mutex_;
  std::map<std::string, int> calls_;
  std::map<std::string, nlohmann::json> last_;
  std::map<std::string, std::string> last_request_id_;
};

inline std::string fake_id(char c) { return "sha256:" + std::string(64, c); }

inline nlohmann::json fake_tool_pose(double x, double y, double z) {
  return {{"position", {x, y, z}},
          {"quaternion", {0.7071067811865476, 0, 0.7071067811865476, 0}},
          {"matrix", {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}},
          {"angles_deg", {{"theta", 90}, {"phi", 0}, {"beta", 0}}}};
}

// The four services with canned answers: T shifts the part by +1 mm in x, each control point
// lies 0.1 mm further along u on the scan.
struct FakeCell {
  FakeService cad{"cad"}, scan{"scan"}, registration{"registration"}, exporter{"export"};
  std::string verdict = "proceed";

  FakeCell() {
    cad.route("/v1/meshes", [](const nlohmann::json& b) {
      return nlohmann::json{{"mesh_id", b.value("artifact", std::string("sha256:x")).substr(7) + "-mm"},
                            {"vertices", 8}, {"triangles", 12}, {"bbox", {{"min", {0, 0, 0}}, {"max", {20, 10, 10}}}}};
    }, 201);
    cad.route("/v1/meshes/{id}/path", [](const nlohmann::json& b) {
      nlohmann::json cps = nlohmann::json::array();
      for (std::size_t k = 0; k < b["rays"].size(); ++k) {
        const double x = b["rays"][k]["origin"][0].get<double>();
        cps.push_back({{"index", k}, {"p1", {x, 0, 50}}, {"p2", {x, 0, 10}}, {"u", {0, 0, -40}}, {"q", {10, 0, 0}},
                       {"approach", fake_tool_pose(x, 0, 50)}, {"weld", fake_tool_pose(x, 0, 10)},
                       {"retreat", fake_tool_pose(x, 0, 50)}});
      }
      return nlohmann::json{{"approach_mode", "bbox"}, {"control_points", cps}};
    });
    cad.route("/v1/meshes/{id}/visible", [](const nlohmann::json& b) {
      nlohmann::json out = {{"cloud", fake_id('1')}, {"count", 1000}, {"visible_area_mm2", 200.0}};
      if (b.contains("points")) {  // the last point is hidden from the scanner
        out["point_visibility"] = nlohmann::json::array();
        for (std::size_t k = 0; k < b["points"].size(); ++k)
          out["point_visibility"].push_back(k + 1 < b["points"].size() ? "visible" : "occluded");
      }
      return out;
    });
    auto scanned = [](const nlohmann::json&) {
      return nlohmann::json{{"cloud", fake_id('2')}, {"mesh", fake_id('3')}, {"points", 5000}, {"report", nlohmann::json::object()}};
    };
    scan.route("/v1/scans/decode", scanned);
    scan.route("/v1/scans/cloud", [](const nlohmann::json&) {
      return nlohmann::json{{"cloud", fake_id('6')}, {"points", 5000}, {"report", {{"mesh_reason", "unorganised cloud"}}}};
    });
    scan.route("/v1/scans/merge", [](const nlohmann::json&) {
      return nlohmann::json{{"cloud", fake_id('4')}, {"points", 9000}, {"patches", nlohmann::json::array()}, {"timing_ms", nlohmann::json::object()}};
    });
    registration.route("/v1/verify", [this](const nlohmann::json& b) {
      nlohmann::json cps = nlohmann::json::array();
      for (std::size_t k = 0; k < b["control_points"].size(); ++k) {
        const auto& p2 = b["control_points"][k]["p2"];
        const double x = p2[0].get<double>() + 1;
        cps.push_back({{"index", k}, {"cad", p2}, {"registered", {x, 0, 10}}, {"translated", {x, 0, 9.9}},
                       {"deviation_mm", 0.1}, {"offset_mm", 0.1}, {"missed", false}, {"approach", {x, 0, 49.9}},
                       {"retreat", {x, 0, 49.9}}, {"orientation", {0.7071067811865476, 0, 0.7071067811865476, 0}},
                       {"u", {0, 0, -1}}});
      }
      nlohmann::json reasons = nlohmann::json::array();
      if (verdict != "proceed") {
        reasons.push_back({{"kind", "local_rmse"}, {"threshold", "local_rmse_mm"}, {"value", 0.9}, {"limit", 0.5},
                           {"control_points", {1}}, {"message", "local RMSE 0.9 mm > 0.5 mm"}});
      }
      return nlohmann::json{{"verdict", verdict},
                            {"reasons", reasons},
                            {"global_rmse_mm", 0.12},
                            {"local_rmse_mm", 0.1},
                            {"residuals", {{"rmse_mm", 0.12}, {"mean_mm", 0.1}, {"median_mm", 0.1}, {"p95_mm", 0.2},
                                           {"max_mm", 0.3}, {"used", 900}, {"excluded", 100}, {"coverage", 0.9}, {"gate_mm", 5}}},
                            {"transform", {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},
                            {"icp", nlohmann::json::object()},
                            {"control_points", cps},
                            {"inputs", nlohmann::json::object()},
                            {"timing_ms", nlohmann::json::object()}};
    });
    exporter.route("/v1/programs", [](const nlohmann::json&) {
      return nlohmann::json{{"programs", {{"rapid", fake_id('7')}, {"krl_src", fake_id('8')}, {"krl_dat", fake_id('9')},
                                          {"xml", fake_id('a')}, {"json", fake_id('b')}}},
                            {"files", {{{"key", "rapid"}, {"artifact", fake_id('7')}, {"file_name", "tee.mod"},
                                        {"media_type", "text/plain"}, {"bytes", 100}}}},
                            {"summary", nlohmann::json::object()},
                            {"warnings", nlohmann::json::array()}};
    }, 201);
    for (auto* s : {&cad, &scan, &registration, &exporter}) s->start();
  }
};

}  // namespace seampath::contract
