// cad service adapter (DESIGN.md §3, §5; proto-json/schemas/cad-*.schema.json).
#include "steps.hpp"

#include "seampath/orchestrator/job_view.hpp"

namespace seampath::orchestrator_steps {
namespace {

std::string mesh_id(const StepContext& ctx) {
  const char* step = orchestrator::is_online(ctx.request) ? "load_scan_mesh" : "load_mesh";
  auto it = ctx.outputs.find(step);
  return it == ctx.outputs.end() ? std::string() : it->second.value("mesh_id", std::string());
}

}  // namespace

StepOutcome load_mesh(const Service& cad, const StepContext& ctx) {
  // The CAD's units and nominal pose go with the load, so every later step sees the placed part.
  return call_json(cad, "/v1/meshes", ctx.request["cad"]);
}

StepOutcome load_scan_mesh(const Service& cad, const StepContext& ctx) {
  // Online mode picks on the scanned surface: the first decoded image's mesh (a PLY in mm).
  const auto& scans = ctx.request["scans"];
  for (std::size_t i = 0; i < scans.size(); ++i) {
    auto out = ctx.outputs.find("scan_" + std::to_string(i));
    if (out != ctx.outputs.end() && out->second.contains("mesh")) {
      return call_json(cad, "/v1/meshes", {{"artifact", out->second["mesh"]}, {"format", "ply"}, {"units", "mm"}});
    }
  }
  return tl::make_unexpected(input_failure("cad", "online mode needs a scanned mesh, and no scan produced one"));
}

StepOutcome make_path(const Service& cad, const StepContext& ctx) {
  const std::string id = mesh_id(ctx);
  if (id.empty()) return tl::make_unexpected(input_failure("cad", "no mesh_id from the mesh step"));
  nlohmann::json body = ctx.request["path"];
  // Online mode picks on a stripe scan's mesh, which has no triangles between the stripes or at
  // the seam's corner, where the rays are aimed: pick on its points unless the job says otherwise.
  if (orchestrator::is_online(ctx.request) && !body.contains("surface")) body["surface"] = "points";
  return call_json(cad, "/v1/meshes/" + id + "/path", body);
}

StepOutcome visible(const Service& cad, const StepContext& ctx) {
  const std::string id = mesh_id(ctx);
  if (id.empty()) return tl::make_unexpected(input_failure("cad", "no mesh_id from the mesh step"));
  auto body = orchestrator::visible_request(ctx.request);
  if (!body) return tl::make_unexpected(input_failure("cad", "visible surface: " + body.error()));
  // The path step runs first (job_plan): each control point's visibility from the scans comes back.
  if (auto path = ctx.outputs.find("path"); path != ctx.outputs.end() && path->second.contains("control_points"))
    (*body)["points"] = orchestrator::visibility_points(path->second["control_points"]);
  return call_json(cad, "/v1/meshes/" + id + "/visible", *body);
}

}  // namespace seampath::orchestrator_steps
