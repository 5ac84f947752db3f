// Paper §6: local RMSE and the go/no-go verdict, every failed condition reported.
#include "seampath/registration/verdict.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace seampath::registration {

const char* to_string(Verdict verdict) { return verdict == Verdict::proceed ? "proceed" : "flagged"; }

const char* to_string(ReasonCode code) {
  switch (code) {
    case ReasonCode::global_rmse: return "global_rmse";
    case ReasonCode::local_rmse: return "local_rmse";
    case ReasonCode::correction_cap: return "correction_cap";
    case ReasonCode::missed: return "missed";
    case ReasonCode::no_control_points: return "no_control_points";
    case ReasonCode::not_registered: return "not_registered";
    case ReasonCode::unconstrained: return "unconstrained";
    case ReasonCode::uncertain: return "uncertain";
    case ReasonCode::face_offset: return "face_offset";
  }
  return "unknown";
}

std::string unseen_reason(const std::string& v) {
  if (v == "occluded") return "occluded from the camera";
  if (v == "shadowed") return "shadowed from the projector";
  if (v == "out_of_range") return "outside the scanner's depth range";
  if (v == "outside_view") return "outside the camera's image";
  return {};
}

VerdictResult decide(double global_rmse_mm, std::span<const TranslatedControlPoint> points,
                     const VerdictOptions& o) {
  VerdictResult v;
  v.global_rmse_mm = global_rmse_mm;
  char buf[256];  // the longest reason (uncertain) is ~190 characters
  auto add = [&](ReasonCode code, std::optional<std::size_t> k, double value, double limit) {
    v.reasons.push_back(VerdictReason{code, k, value, limit, buf});
  };
  if (!std::isfinite(global_rmse_mm)) {
    std::snprintf(buf, sizeof buf, "no global RMSE: the CAD was not registered to the scan");
    add(ReasonCode::not_registered, std::nullopt, 0, o.global_rmse_mm);
  } else if (global_rmse_mm > o.global_rmse_mm) {
    std::snprintf(buf, sizeof buf, "global RMSE %.3f mm exceeds %.3f mm", global_rmse_mm, o.global_rmse_mm);
    add(ReasonCode::global_rmse, std::nullopt, global_rmse_mm, o.global_rmse_mm);
  }
  if (points.empty()) {
    std::snprintf(buf, sizeof buf, "no control points");
    add(ReasonCode::no_control_points, std::nullopt, 0, 0);
  }
  double sum2 = 0;
  std::size_t found = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    if (p.missed) {
      const char* why = p.miss_reason.empty() ? "its approach line crosses no scanned surface" : p.miss_reason.c_str();
      std::snprintf(buf, sizeof buf, "control point %zu missed: %s", k, why);
      add(ReasonCode::missed, k, 0, 0);
      continue;
    }
    sum2 += p.deviation_mm * p.deviation_mm;
    ++found;
    if (p.deviation_mm > o.max_correction_mm) {
      std::snprintf(buf, sizeof buf, "control point %zu moved %.3f mm, more than the %.3f mm cap", k, p.deviation_mm,
                    o.max_correction_mm);
      add(ReasonCode::correction_cap, k, p.deviation_mm, o.max_correction_mm);
    }
    if (o.max_uncertainty_mm > 0 && p.uncertainty_mm > o.max_uncertainty_mm) {
      std::snprintf(buf, sizeof buf,
                    "control point %zu: the scan leaves its place uncertain by %.3f mm across the seam (1σ, from its noise and from fits of its points that disagree), "
                    "more than %.3f mm", k, p.uncertainty_mm, o.max_uncertainty_mm);
      add(ReasonCode::uncertain, k, p.uncertainty_mm, o.max_uncertainty_mm);
    }
  }
  v.local_rmse_mm = found ? std::sqrt(sum2 / static_cast<double>(found)) : 0;
  if (v.local_rmse_mm > o.local_rmse_mm) {
    std::snprintf(buf, sizeof buf, "local RMSE %.3f mm exceeds %.3f mm", v.local_rmse_mm, o.local_rmse_mm);
    add(ReasonCode::local_rmse, std::nullopt, v.local_rmse_mm, o.local_rmse_mm);
  }
  v.verdict = v.reasons.empty() ? Verdict::proceed : Verdict::flagged;
  return v;
}

}  // namespace seampath::registration
