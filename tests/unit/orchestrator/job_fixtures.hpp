#pragma once
// Canned service outputs and a scripted fake StepExecutor for the job engine tests.
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "seampath/orchestrator/job_engine.hpp"

namespace seampath::orchestrator::test {

inline nlohmann::json pose(double x, double y, double z) {
  // The method's frame with x down (−z of the base), y along +x: quaternion of R = [[0,1,0],[0,0,1],[−1,0,0]]ᵀ…
  // any unit quaternion serves; this one is a 90° turn about y.
  return {{"position", {x, y, z}}, {"quaternion", {0.7071067811865476, 0, 0.7071067811865476, 0}}};
}

inline nlohmann::json job_request(int scans = 1, bool cad = true) {
  nlohmann::json scan = {{"image", "sha256:" + std::string(64, 'a')},
                         {"calibration", nlohmann::json::object()},
                         {"robot_pose", {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}},
                         {"hand_eye", {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}}};
  nlohmann::json r = {{"path", {{"rays", {{{"origin", {0, 0, 300}}, {"direction", {0, 0, -1}}},
                                         {{"origin", {10, 0, 300}}, {"direction", {0, 0, -1}}}}}}},
                      {"scans", nlohmann::json::array()}};
  for (int i = 0; i < scans; ++i) r["scans"].push_back(scan);
  if (cad) r["cad"] = {{"artifact", "sha256:" + std::string(64, 'c')}};
  return r;
}

// The outputs a sound job's services give: T shifts by +1 in x; point k is translated by 0.1·(k+1) in z.
inline nlohmann::json canned_output(std::string_view step, const std::string& verdict = "proceed") {
  if (step == "load_mesh" || step == "load_scan_mesh") return {{"mesh_id", std::string(64, 'c') + "-mm"}};
  if (step == "path") {
    nlohmann::json cps = nlohmann::json::array();
    for (int k = 0; k < 2; ++k) {
      const double x = 10.0 * k;
      cps.push_back({{"index", k}, {"p1", {x, 0, 50}}, {"p2", {x, 0, 10}}, {"u", {0, 0, -40}},
                     {"approach", pose(x, 0, 50)}, {"weld", pose(x, 0, 10)}, {"retreat", pose(x, 0, 50)}});
    }
    return {{"approach_mode", "bbox"}, {"control_points", cps}};
  }
  if (step == "visible") return {{"cloud", "sha256:" + std::string(64, '1')}, {"count", 100}};
  if (step.starts_with("scan_")) {
    return {{"cloud", "sha256:" + std::string(64, '2')}, {"mesh", "sha256:" + std::string(64, '3')}, {"points", 10}};
  }
  if (step == "merge") return {{"cloud", "sha256:" + std::string(64, '4')}};
  if (step == "verify") {
    return {{"verdict", verdict},
            {"global_rmse_mm", 0.1},
            {"local_rmse_mm", 0.2},
            {"reasons", verdict == "proceed" ? nlohmann::json::array() : nlohmann::json::array({"local_rmse_mm"})},
            {"transform", {{1, 0, 0, 1}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}},
            {"control_points", {{{"registered", {1, 0, 10}}, {"translated", {1, 0, 10.1}}, {"deviation_mm", 0.1}},
                                {{"registered", {11, 0, 10}}, {"translated", {11, 0, 10.2}}, {"deviation_mm", 0.2}}}}};
  }
  if (step == "export") return {{"programs", {{"rapid", "sha256:" + std::string(64, '5')}}}};
  return nullptr;
}

// Answers from canned_output unless a script for the step says otherwise; counts calls.
class FakeExecutor final : public StepExecutor {
 public:
  using Script = std::function<StepOutcome(int call)>;
  std::string verdict = "proceed";
  std::map<std::string, Script> scripts;
  std::function<void(std::string_view)> before;  // e.g. cancels the job at a step

  StepOutcome run(std::string_view step, const StepContext&) override {
    int call;
    {
      std::lock_guard lock(mutex_);
      call = ++calls_[std::string(step)];
    }
    if (before) before(step);
    if (auto it = scripts.find(std::string(step)); it != scripts.end()) return it->second(call);
    return canned_output(step, verdict);
  }
  int calls(const std::string& step) {
    std::lock_guard lock(mutex_);
    return calls_[step];
  }

 private:
  std::mutex mutex_;
  std::map<std::string, int> calls_;
};

}  // namespace seampath::orchestrator::test
