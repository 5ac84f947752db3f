// scan service adapter (DESIGN.md §4; proto-json/schemas/scan-*.schema.json).
#include "steps.hpp"

namespace seampath::orchestrator_steps {

StepOutcome scan(const Service& service, const StepContext& ctx, int index) {
  const auto& s = ctx.request["scans"][static_cast<std::size_t>(index)];
  // The job's scan objects have exactly the members of the scan service's requests.
  return call_json(service, s.contains("image") ? "/v1/scans/decode" : "/v1/scans/cloud", s);
}

StepOutcome merge(const Service& service, const StepContext& ctx) {
  // Each decoded or ingested cloud is already in the base frame: identity poses.
  nlohmann::json patches = nlohmann::json::array();
  for (std::size_t i = 0; i < ctx.request["scans"].size(); ++i) {
    auto out = ctx.outputs.find("scan_" + std::to_string(i));
    if (out == ctx.outputs.end() || !out->second.contains("cloud")) {
      return tl::make_unexpected(input_failure("scan", "scan_" + std::to_string(i) + " has no cloud"));
    }
    patches.push_back({{"cloud", out->second["cloud"]}, {"format", "ply"}});
  }
  nlohmann::json body = ctx.request.value("merge", nlohmann::json::object());
  // Decoded stripe images are merged with every view's points as measured, unless the job asks
  // for a voxel grid: the route's default 1 mm averaging mixes the two faces' points at a seam's
  // corner where views overlap, and two views came out worse than either alone (sample cell:
  // 0.15 mm from the true seam, against 0.01–0.02 mm for each view and for both with every point
  // kept). Dense clouds (a LiDAR) keep the route's default.
  bool images = true;
  for (const auto& s : ctx.request["scans"]) images = images && s.contains("image");
  if (images && !body.contains("voxel_mm")) body["voxel_mm"] = 0;
  body["patches"] = std::move(patches);
  return call_json(service, "/v1/scans/merge", body);
}

}  // namespace seampath::orchestrator_steps
