// POST /v1/verify: the shared inputs, the control points and thresholds, core::verify (ICP, global
// residuals, control points, local RMSE, verdict), and optionally the per-point residual PLY.
#include <algorithm>
#include <vector>

#include "control_point_codec.hpp"
#include "problems.hpp"
#include "request_inputs.hpp"
#include "result_codec.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/service/json_request.hpp"
#include "service.hpp"

// The verdict's thresholds under their JSON names (ranges checked by the schema).
namespace seampath::registration {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(VerdictOptions, global_rmse_mm, local_rmse_mm, max_correction_mm,
                                                max_uncertainty_mm, max_face_offset_mm)
}  // namespace seampath::registration

namespace seampath::registration_api {
namespace {

registration::VerifyOptions verify_options(const nlohmann::json& body, const registration::IcpOptions& icp) {
  registration::VerifyOptions o;  // ranges checked by the schema
  o.icp = icp;
  o.residual_gate_mm = body.value("residual_gate_mm", 0.0);
  o.control_points.search_mm = body.value("control_point_search_mm", o.control_points.search_mm);
  o.verdict = body.value("thresholds", o.verdict);
  o.control_point_visibility = body.value("control_point_visibility", o.control_point_visibility);
  return o;
}

// The registered sample (base frame) with each point's residual; NaN marks the excluded points.
std::string residual_ply(const geom::PointCloud& cad_sample, const registration::VerifyResult& r) {
  const geom::PointCloud registered = geom::transformed(cad_sample, r.icp.T_scan_cad);
  std::vector<float> residual(r.residuals.distance_mm.begin(), r.residuals.distance_mm.end());
  const cloud::PlyScalarColumn columns[] = {{"residual_mm", std::span<const float>(residual)}};
  return cloud::encode_ply(registered, columns);
}

}  // namespace

http::Response RegistrationService::verify(const http::Request& req) {
  const auto start = Clock::now();
  auto body = service::parse_json_request(req, "registration-verify-request.schema.json");
  if (!body) return body.error();
  const nlohmann::json& list = (*body)["control_points"];
  if (list.size() > limits_.max_control_points) {
    return http::field_problem("/control_points", "at most " + std::to_string(limits_.max_control_points) +
                                                      " control points per request (--max-control-points)");
  }
  auto control_points = decode_control_points(list, "/control_points");
  if (!control_points) return control_points.error();
  auto in = read_request_inputs(*body, artifacts_, surfaces_, limits_);
  if (!in) return in.error();
  const registration::VerifyOptions options = verify_options(*body, in->icp);

  auto result = registration::verify(in->cad_sample, in->scan.surface(), *control_points, in->T_init, options);
  if (!result) return problem_for(result.error(), in->scan_pointer);
  nlohmann::json out = encode_verify(*result, options.residual_gate_mm > 0 ? options.residual_gate_mm
                                                                          : options.icp.max_correspondence_mm);
  out["inputs"] = encode_inputs(*in);
  nlohmann::json timing = {{"read", in->read_ms},
                           {"surface", in->scan.build_ms},
                           {"icp", result->icp.timing.total_ms},
                           {"rmse_and_control_points", std::max(0.0, result->total_ms - result->icp.timing.total_ms)}};
  if (body->value("want_residuals", false)) {
    const auto t = Clock::now();
    auto ref = artifacts_.put(residual_ply(in->cad_sample, *result), "application/x-ply");
    if (!ref) return artifacts::problem_for(ref.error());
    out["residuals_artifact"] = ref->id.str();
    timing["residuals_artifact"] = ms_since(t);
  }
  timing["total"] = ms_since(start);
  out["timing_ms"] = std::move(timing);
  return service::json_ok(200, out);
}

}  // namespace seampath::registration_api
