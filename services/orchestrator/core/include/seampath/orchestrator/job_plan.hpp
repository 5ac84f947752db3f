#pragma once
// The step sequence of a job (issue 7 point 1), as a pure function of its request:
//   with cad:  load_mesh → path → visible → scan_0 … scan_n−1 → [merge] → verify → export
//   online:    scan_0 … scan_n−1 → [merge] → load_scan_mesh → path → export
// merge only when there are several scans; export only when the verdict is "proceed".
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace seampath::orchestrator {

using StepOutputs = std::map<std::string, nlohmann::json, std::less<>>;

std::vector<std::string> plan_steps(const nlohmann::json& request);
bool is_online(const nlohmann::json& request);
// "scan_3" → 3; -1 for any other step.
int scan_index(std::string_view step);
// The step whose output holds the job's scan cloud: "merge" with several scans, else "scan_0".
std::string final_scan_step(const nlohmann::json& request);
// False for a step the outputs so far make pointless (export after a flagged verdict).
bool should_run(std::string_view step, const StepOutputs& outputs);

}  // namespace seampath::orchestrator
