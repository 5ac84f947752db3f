#pragma once
// The JSON the job routes answer with (proto-json/schemas/job*.schema.json).
#include <vector>

#include <nlohmann/json.hpp>

#include "seampath/orchestrator/job_model.hpp"

namespace seampath::orchestrator_api {

nlohmann::json job_json(const orchestrator::JobRecord& job, const std::vector<orchestrator::StepRecord>& steps);
nlohmann::json job_summary_json(const orchestrator::JobRecord& job);
// The artifacts a step's output names: its top-level artifact ids (cloud, mesh, …) and programs.
nlohmann::json step_artifacts(const nlohmann::json& output);

}  // namespace seampath::orchestrator_api
