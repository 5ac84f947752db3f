// registration service adapter: POST /v1/verify (registration-verify-request.schema.json).
// Request: the visible CAD sample, the scan's cloud (always its points, never the grid mesh: a
// stripe scan's mesh has no triangles across stripes or at a seam's corner, where the control
// points are, while the points are there; the decoded cloud carries the grid normals), the
// cad path step's control points as they are, the visible step's state of each (see below), the
// job's thresholds and `registration` options, and want_residuals (default on: the residual
// artifact shows up among the step's artifacts).
// The response (registration-verify-response.schema.json) is normalised to the form
// job_result.hpp documents; it is also kept whole as service_response.
#include "steps.hpp"

#include "seampath/orchestrator/job_plan.hpp"

namespace seampath::orchestrator_steps {
namespace {

nlohmann::json verify_body(const StepContext& ctx) {
  const auto& scan = ctx.outputs.at(orchestrator::final_scan_step(ctx.request));
  const nlohmann::json& cps = ctx.outputs.at("path")["control_points"];
  nlohmann::json body = ctx.request.value("registration", nlohmann::json::object());
  body["cad_sample"] = ctx.outputs.at("visible")["cloud"];
  body["scan"] = {{"cloud", scan["cloud"]}};
  body["control_points"] = cps;
  // One state per control point, in their order: "visible", "outside_view", "out_of_range",
  // "occluded" or "shadowed" (cad-visible-response.schema.json), so that a point the scan
  // cannot see is reported with its reason.
  const auto& visible = ctx.outputs.at("visible");
  if (visible.contains("point_visibility"))
    body["control_point_visibility"] = visible["point_visibility"];
  nlohmann::json thresholds = {{"global_rmse_mm", 0.5}, {"local_rmse_mm", 0.5}};
  if (ctx.request.contains("thresholds")) thresholds.update(ctx.request["thresholds"]);
  body["thresholds"] = std::move(thresholds);
  // The per-point residuals as an artifact (the HMI's deviation heatmap), unless the job's
  // registration block says otherwise.
  if (!body.contains("want_residuals")) body["want_residuals"] = true;
  return body;
}

// Accepts the member names of the issue text and a few nested variants.
nlohmann::json normalise(const nlohmann::json& r) {
  nlohmann::json out;
  nlohmann::json verdict = first_of(r, {"/verdict/decision", "/verdict/verdict", "/verdict"});
  out["verdict"] = verdict.is_string() ? verdict : nlohmann::json("flagged");
  out["global_rmse_mm"] = first_of(r, {"/global_rmse_mm", "/global/rmse_mm", "/residuals/rmse_mm", "/verdict/global_rmse_mm"});
  out["local_rmse_mm"] = first_of(r, {"/local_rmse_mm", "/local/rmse_mm", "/verdict/local_rmse_mm"});
  out["transform"] = first_of(r, {"/transform", "/icp/transform"});
  nlohmann::json reasons = first_of(r, {"/reasons", "/verdict/reasons"});
  out["reasons"] = reasons.is_array() ? reasons : nlohmann::json::array();
  nlohmann::json cps = nlohmann::json::array();
  for (const auto& cp : r.value("control_points", nlohmann::json::array())) {
    nlohmann::json c = {{"registered", first_of(cp, {"/registered", "/registered_p2"})},
                        {"translated", first_of(cp, {"/translated", "/translated_p2"})}};
    if (auto d = first_of(cp, {"/deviation_mm"}); d.is_number()) c["deviation_mm"] = d;
    if (c["registered"].is_null()) c.erase("registered");
    cps.push_back(std::move(c));
  }
  out["control_points"] = std::move(cps);
  out["service_response"] = r;  // kept whole, for the step's record and later alignment
  return out;
}

}  // namespace

StepOutcome verify(const Service& registration, const StepContext& ctx) {
  for (const char* needed : {"path", "visible"}) {
    if (!ctx.outputs.contains(needed)) return tl::make_unexpected(input_failure("registration", std::string("no ") + needed + " output"));
  }
  if (!ctx.outputs.contains(orchestrator::final_scan_step(ctx.request))) {
    return tl::make_unexpected(input_failure("registration", "no scan output"));
  }
  auto res = call_json(registration, "/v1/verify", verify_body(ctx));
  if (!res) return res;
  nlohmann::json out = normalise(*res);
  if (!out["transform"].is_array()) {
    return tl::make_unexpected(input_failure("registration", "the registration service's response has no transform"));
  }
  return out;
}

}  // namespace seampath::orchestrator_steps
