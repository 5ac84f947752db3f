// POST /v1/scans/merge: patches, each a cloud artifact with its pose (base ← patch), into one
// cloud in the base frame by scan::merge (normals per patch in its own frame, optional GICP of
// each patch onto the earlier ones, voxel averaging). All patches are read before merging, so a
// bad patch fails the request before any compute.
#include "merge_route.hpp"

#include <vector>

#include "request_helpers.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/scan/cloud_merge.hpp"
#include "seampath/service/json_request.hpp"

// The merge options under their JSON names (ranges checked by the schema); members left out keep
// the core's defaults, and so do the ones the API does not expose (normals, ICP epsilons).
namespace seampath::scan {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(IcpOptions, max_correspondence_mm, max_iterations)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(MergeOptions, voxel_mm, refine_icp, icp)
}  // namespace seampath::scan

namespace seampath::scan_api {
namespace {

scan::MergeOptions merge_options(const nlohmann::json& body) { return body.get<scan::MergeOptions>(); }

}  // namespace

http::Response merge_patches(const http::Request& req, artifacts::ArtifactClient& artifacts,
                             const ScanLimits& limits) {
  auto body = service::parse_json_request(req, "scan-merge-request.schema.json");
  if (!body) return body.error();
  const nlohmann::json& specs = (*body)["patches"];
  if (specs.size() > limits.max_merge_patches) {
    return http::field_problem("/patches", "at most " + std::to_string(limits.max_merge_patches) +
                                               " patches per merge (--max-merge-patches)");
  }
  const scan::MergeOptions options = merge_options(*body);

  const auto start = Clock::now();
  std::vector<scan::Patch> patches;
  nlohmann::json reports = nlohmann::json::array();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const std::string at = "/patches/" + std::to_string(k);
    auto pose = optional_pose(specs[k], "pose", at);
    if (!pose) return pose.error();
    auto read = read_cloud_input(artifacts, specs[k], at);
    if (!read) return read.error();
    // PCA needs 3 neighbours; without normals for every patch the merged cloud would have none.
    if (!read->cloud.has_normals() && read->cloud.points.size() < 3) {
      return http::field_problem(at + "/cloud", "a patch without normals needs at least 3 points to estimate them");
    }
    reports.push_back({{"points_read", read->cloud.points.size()}, {"dropped_non_finite", read->dropped_non_finite}});
    patches.push_back({std::move(read->cloud), *pose});
  }
  const double read_ms = ms_since(start);

  const auto merge_start = Clock::now();
  const scan::MergeResult merged = scan::merge(patches, options);
  const double merge_ms = ms_since(merge_start);
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const scan::PatchReport& p = merged.patches[k];
    reports[k]["refined"] = p.refined;
    reports[k]["converged"] = p.converged;
    reports[k]["correction"] = geom::encode_transform(p.correction);
    reports[k]["fitness_mm2"] = p.fitness_mm2;
  }

  auto ref = artifacts.put(cloud::encode_ply(merged.cloud), "application/x-ply");
  if (!ref) return artifacts::problem_for(ref.error());
  return service::json_ok(200, {{"cloud", ref->id.str()},
                                {"points", merged.cloud.points.size()},
                                {"report", {{"patches", std::move(reports)},
                                            {"timing_ms", {{"read", read_ms}, {"merge", merge_ms},
                                                           {"total", ms_since(start)}}}}}});
}

}  // namespace seampath::scan_api
