#include "result_codec.hpp"

#include <cmath>

#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::registration_api {
namespace {

using namespace registration;

nlohmann::json encode_conditioning(const Conditioning& c) {
  nlohmann::json weak = nlohmann::json::array();
  for (const WeakDirection& w : c.weak) {
    // An infinite expected error (no information at all) is null: JSON has no infinity.
    auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    nlohmann::json j = {{"kind", w.translation ? "translation" : "rotation"},
                        {"axis", geom::encode_point(w.axis)},
                        {"ratio", w.ratio},
                        {"expected_error_mm", finite(w.expected_error_mm)},
                        {"description", w.description}};
    if (!w.translation) j["expected_error_deg"] = finite(w.expected_error_deg);
    weak.push_back(std::move(j));
  }
  nlohmann::json eigenvalues = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) eigenvalues.push_back(c.eigenvalues(k));
  return {{"ratio", c.ratio}, {"eigenvalues", std::move(eigenvalues)}, {"length_scale_mm", c.length_scale_mm},
          {"noise_mm", c.noise_mm},
          {"centre", geom::encode_point(c.centre)}, {"weak", std::move(weak)}};
}

// The threshold a reason broke, by the name the request gave it.
const char* threshold_of(ReasonCode code) {
  switch (code) {
    case ReasonCode::global_rmse: return "global_rmse_mm";
    case ReasonCode::local_rmse: return "local_rmse_mm";
    case ReasonCode::correction_cap: return "max_correction_mm";
    case ReasonCode::uncertain: return "max_uncertainty_mm";
    case ReasonCode::face_offset: return "max_face_offset_mm";
    case ReasonCode::missed:
    case ReasonCode::no_control_points:
    case ReasonCode::not_registered:
    case ReasonCode::unconstrained: break;
  }
  return nullptr;
}

// A local RMSE above its threshold also names the control points that put it there: those whose
// own deviation exceeds the threshold (never none, since an RMS is at most its largest term).
nlohmann::json encode_reason(const VerdictReason& r, const std::vector<TranslatedControlPoint>& points) {
  nlohmann::json j = {{"kind", to_string(r.code)}, {"value", r.value}, {"limit", r.limit}, {"message", r.message}};
  if (const char* t = threshold_of(r.code)) j["threshold"] = t;
  if (r.control_point) j["control_point"] = *r.control_point;
  if (r.code == ReasonCode::local_rmse) {
    nlohmann::json culprits = nlohmann::json::array();
    for (std::size_t k = 0; k < points.size(); ++k)
      if (!points[k].missed && points[k].deviation_mm > r.limit) culprits.push_back(k);
    j["control_points"] = std::move(culprits);
  }
  return j;
}

nlohmann::json encode_control_point(std::size_t index, const TranslatedControlPoint& p) {
  nlohmann::json j = {{"index", index},
                      {"cad", geom::encode_point(p.cad)},
                      {"registered", geom::encode_point(p.registered)},
                      {"translated", geom::encode_point(p.translated)},
                      {"deviation_mm", p.deviation_mm},
                      {"offset_mm", p.offset_mm},
                      {"missed", p.missed},
                      {"approach", geom::encode_point(p.approach)},
                      {"retreat", geom::encode_point(p.retreat)},
                      {"orientation", geom::encode_quaternion(p.orientation)},
                      {"u", geom::encode_point(p.u)}};
  if (!p.missed) j["surface_normal"] = geom::encode_point(p.surface_normal), j["uncertainty_mm"] = p.uncertainty_mm;
  if (p.missed && !p.miss_reason.empty()) j["miss_reason"] = p.miss_reason;
  if (p.on_seam) j["on_seam"] = true, j["lateral_mm"] = p.lateral_mm;
  if (p.on_model_faces) j["on_model_faces"] = true;
  return j;
}

nlohmann::json encode_residuals(const SurfaceResiduals& r, double gate_mm) {
  return {{"rmse_mm", r.stats.rmse_mm}, {"mean_mm", r.stats.mean_mm}, {"median_mm", r.stats.median_mm},
          {"p95_mm", r.stats.p95_mm},   {"max_mm", r.stats.max_mm},   {"used", r.used},
          {"excluded", r.excluded},     {"coverage", r.coverage},     {"gate_mm", gate_mm}};
}

}  // namespace

nlohmann::json encode_icp(const IcpResult& r) {
  return {{"transform", geom::encode_transform(r.T_scan_cad)},
          {"iterations", r.iterations},
          {"sample_points", r.sample_points},
          {"stop_reason", to_string(r.stop)},
          {"stop_message", r.stop_message},
          {"converged", r.converged},
          {"fitness", r.fitness},
          {"rmse_mm", r.rmse_mm},
          {"correspondences", r.correspondences},
          {"conditioning", encode_conditioning(r.conditioning)},
          {"warnings", r.warnings},
          {"timing_ms", {{"setup", r.timing.setup_ms}, {"correspondences", r.timing.correspondences_ms},
                         {"solve", r.timing.solve_ms}, {"icp", r.timing.total_ms}}}};
}

nlohmann::json encode_verify(const VerifyResult& r, double residual_gate_mm) {
  nlohmann::json reasons = nlohmann::json::array();
  for (const VerdictReason& reason : r.verdict.reasons) reasons.push_back(encode_reason(reason, r.control_points));
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t k = 0; k < r.control_points.size(); ++k) points.push_back(encode_control_point(k, r.control_points[k]));
  // Not registered: the core's NaN becomes null, which JSON can carry and a reader cannot mistake for 0.
  nlohmann::json global = std::isfinite(r.verdict.global_rmse_mm) ? nlohmann::json(r.verdict.global_rmse_mm) : nlohmann::json();
  nlohmann::json notes = nlohmann::json::array();
  for (const VerdictNote& n : r.verdict.notes) notes.push_back({{"kind", n.code}, {"message", n.message}});
  return {{"verdict", to_string(r.verdict.verdict)},
          {"reasons", std::move(reasons)},
          {"notes", std::move(notes)},
          {"global_rmse_mm", std::move(global)},
          {"local_rmse_mm", r.verdict.local_rmse_mm},
          {"residuals", encode_residuals(r.residuals, residual_gate_mm)},
          {"transform", geom::encode_transform(r.icp.T_scan_cad)},
          {"icp", encode_icp(r.icp)},
          {"control_points", std::move(points)}};
}

}  // namespace seampath::registration_api
