#include "job_json.hpp"

#include "seampath/orchestrator/job_engine.hpp"

namespace seampath::orchestrator_api {
namespace {

using orchestrator::to_string;

void set_if(nlohmann::json& out, const char* key, const std::string& value) {
  if (!value.empty()) out[key] = value;
}

bool is_artifact_id(const nlohmann::json& v) {
  return v.is_string() && v.get_ref<const std::string&>().starts_with("sha256:");
}

void collect(const nlohmann::json& from, nlohmann::json& into) {
  if (!from.is_object()) return;
  for (const auto& [key, value] : from.items()) {
    if (is_artifact_id(value) && !into.contains(key)) into[key] = value;
  }
}

}  // namespace

nlohmann::json step_artifacts(const nlohmann::json& output) {
  nlohmann::json out = nlohmann::json::object();
  if (!output.is_object()) return out;
  collect(output, out);
  if (output.contains("programs")) collect(output["programs"], out);
  if (output.contains("service_response")) collect(output["service_response"], out);
  return out;
}

nlohmann::json job_summary_json(const orchestrator::JobRecord& job) {
  nlohmann::json out = {{"id", job.id}, {"state", to_string(job.state)}, {"created_at", job.created_at},
                        {"updated_at", job.updated_at}};
  if (job.request.is_object() && job.request.contains("label")) out["label"] = job.request["label"];
  if (job.result.is_object() && job.result.contains("verdict")) out["verdict"] = job.result["verdict"];
  set_if(out, "started_at", job.started_at);
  set_if(out, "finished_at", job.finished_at);
  return out;
}

nlohmann::json job_json(const orchestrator::JobRecord& job, const std::vector<orchestrator::StepRecord>& steps) {
  nlohmann::json out = job_summary_json(job);
  out.erase("verdict");  // the result carries it
  out["cancel_requested"] = job.cancel_requested;
  if (job.idempotency_key) out["idempotency_key"] = *job.idempotency_key;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : steps) {
    nlohmann::json step = {{"name", s.name},
                           {"service", orchestrator::service_of(s.name)},
                           {"state", to_string(s.state)},
                           {"attempt", s.attempt},
                           {"artifacts", step_artifacts(s.output)}};
    set_if(step, "started_at", s.started_at);
    set_if(step, "finished_at", s.finished_at);
    if (!s.error.is_null()) step["error"] = s.error;
    list.push_back(std::move(step));
  }
  out["steps"] = std::move(list);
  if (!job.result.is_null()) out["result"] = job.result;
  if (!job.error.is_null()) out["error"] = job.error;
  out["request"] = job.request;
  return out;
}

}  // namespace seampath::orchestrator_api
