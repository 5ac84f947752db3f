// export service adapter: POST /v1/programs (export-programs-request.schema.json).
// Request: the job's `export` block as given (`formats`, default rapid, krl, xml, json, and
// `settings`) and `path`: per control point the approach, weld and retreat poses in the base
// frame after registration and translation. The response's files become {"programs": {key: id}}.
#include "steps.hpp"

#include "seampath/orchestrator/job_result.hpp"

namespace seampath::orchestrator_steps {
namespace {

// {"programs": {"rapid": id}} or {"programs": {"rapid": {"artifact": id, …}}} or
// {"files": [{"key"|"format": "rapid", "artifact"|"id": id}]}.
nlohmann::json programs_of(const nlohmann::json& r) {
  nlohmann::json out = nlohmann::json::object();
  if (r.contains("programs") && r["programs"].is_object()) {
    for (const auto& [key, value] : r["programs"].items()) {
      nlohmann::json id = value.is_object() ? first_of(value, {"/artifact", "/id"}) : value;
      if (id.is_string()) out[key] = id;
    }
  }
  if (r.contains("files") && r["files"].is_array()) {
    for (const auto& f : r["files"]) {
      nlohmann::json key = first_of(f, {"/key", "/format"});
      nlohmann::json id = first_of(f, {"/artifact", "/id"});
      if (key.is_string() && id.is_string()) out[key.get<std::string>()] = id;
    }
  }
  return out;
}

}  // namespace

StepOutcome export_programs(const Service& exporter, const StepContext& ctx) {
  auto path = orchestrator::verified_path(ctx.request, ctx.outputs);
  if (!path) return tl::make_unexpected(input_failure("export", path.error()));
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : *path) {
    points.push_back({{"approach", p.approach}, {"weld", p.weld}, {"retreat", p.retreat}});
  }
  nlohmann::json body = ctx.request.value("export", nlohmann::json::object());
  if (!body.contains("formats")) body["formats"] = {"rapid", "krl", "xml", "json"};
  body["path"] = std::move(points);
  auto res = call_json(exporter, "/v1/programs", body);
  if (!res) return res;
  return nlohmann::json{{"programs", programs_of(*res)}, {"service_response", *res}};
}

}  // namespace seampath::orchestrator_steps
