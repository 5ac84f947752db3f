#include "seampath/orchestrator/job_plan.hpp"

#include <charconv>

namespace seampath::orchestrator {

bool is_online(const nlohmann::json& request) { return !request.contains("cad"); }

std::vector<std::string> plan_steps(const nlohmann::json& request) {
  std::vector<std::string> steps;
  const bool online = is_online(request);
  if (!online) steps = {"load_mesh", "path", "visible"};
  const std::size_t scans = request.contains("scans") ? request["scans"].size() : 0;
  for (std::size_t i = 0; i < scans; ++i) steps.push_back("scan_" + std::to_string(i));
  if (scans > 1) steps.emplace_back("merge");
  if (online) {
    steps.emplace_back("load_scan_mesh");
    steps.emplace_back("path");
  } else {
    steps.emplace_back("verify");
  }
  steps.emplace_back("export");
  return steps;
}

int scan_index(std::string_view step) {
  if (!step.starts_with("scan_")) return -1;
  int index = -1;
  const auto digits = step.substr(5);
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  return ec == std::errc{} && end == digits.data() + digits.size() ? index : -1;
}

std::string final_scan_step(const nlohmann::json& request) {
  return request.contains("scans") && request["scans"].size() > 1 ? "merge" : "scan_0";
}

bool should_run(std::string_view step, const StepOutputs& outputs) {
  if (step != "export") return true;
  auto verify = outputs.find("verify");
  if (verify == outputs.end()) return true;  // online mode: nothing was verified, nothing to hold back
  return verify->second.value("verdict", "") == "proceed";
}

}  // namespace seampath::orchestrator
