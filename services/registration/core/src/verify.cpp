// Steps 1–5 chained; each step's errors pass through unchanged.
#include "seampath/registration/verify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "face_offsets.hpp"
#include "model_faces.hpp"
#include "point_uncertainty.hpp"

namespace seampath::registration {
namespace {
constexpr double kAcrossShare = 0.5;  // of a weak direction's motion at a control point, across the seam
constexpr std::size_t kMinFaceSamples = 100;  // a face with fewer matched samples is judged only if well measured
constexpr std::size_t kMinSmallFaceSamples = 50;  // one with fewer, never
constexpr double kMedianStandardError = 1.2533;   // × σ/√n: a Gaussian sample's median
constexpr double kAlongWeakCos = 0.5;        // a face whose normal is within 60° of a weak translation
}  // namespace

tl::expected<VerifyResult, Error> verify(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                         std::span<const path::ControlPointFrames> control_points,
                                         const Eigen::Isometry3d& T_init, const VerifyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  VerifyResult out;
  auto icp = register_icp(cad_sample, scan, T_init, options.icp);
  if (!icp) return tl::unexpected(icp.error());
  out.icp = std::move(*icp);
  const double gate = options.residual_gate_mm > 0 ? options.residual_gate_mm : options.icp.max_correspondence_mm;
  auto residuals = surface_residuals(cad_sample.points, out.icp.T_scan_cad, scan, {gate, options.icp.threads}, cad_sample.normals);
  if (!residuals) return tl::unexpected(residuals.error());
  out.residuals = std::move(*residuals);
  const FacesAt faces_at = [&](std::size_t k) {
    return detail::model_faces_at(control_points[k].weld, cad_sample, out.icp.T_scan_cad);
  };
  auto moved = translate_control_points(control_points, out.icp.T_scan_cad, scan, options.control_points, faces_at);
  if (!moved) return tl::unexpected(moved.error());
  out.control_points = std::move(*moved);
  // A point the scanner could not see is missed whatever the scan has near its line: what lies
  // there is some other surface (the far side of a web), and a guess is worse than no point.
  for (std::size_t k = 0; k < out.control_points.size() && k < options.control_point_visibility.size(); ++k) {
    const std::string why = unseen_reason(options.control_point_visibility[k]);
    TranslatedControlPoint& cp = out.control_points[k];
    if (why.empty()) continue;
    cp.miss_reason = why;
    if (cp.missed) continue;
    const geom::Vec3 back = cp.registered - cp.translated;
    cp.missed = true, cp.on_seam = false, cp.on_model_faces = false, cp.lateral_mm = 0;
    cp.translated = cp.registered, cp.approach += back, cp.retreat += back;
    cp.deviation_mm = 0, cp.offset_mm = 0, cp.surface_normal = geom::Vec3::Zero();
  }
  for (std::size_t k = 0; k < out.control_points.size() && k < control_points.size(); ++k) {
    TranslatedControlPoint& cp = out.control_points[k];
    if (cp.missed) continue;
    cp.covariance = detail::point_covariance(cp, out.icp.conditioning);
    cp.uncertainty_mm = detail::across_seam_sigma(cp.covariance, out.icp.T_scan_cad.linear() * control_points[k].q);
  }
  const bool registered = out.icp.stop != StopReason::no_overlap && out.residuals.used > 0;
  out.verdict = decide(registered ? out.residuals.stats.rmse_mm : std::numeric_limits<double>::quiet_NaN(),
                       out.control_points, options.verdict);
  // A weak direction moves the part where nothing measures it. Along a straight seam that does
  // not matter (the torch runs along it anyway): a note. Where it moves a control point across
  // the seam, off both its approach line (which the scan measures) and the seam's direction,
  // the weld's place is a guess: flagged.
  for (const WeakDirection& w : out.icp.conditioning.weak) {
    std::optional<std::size_t> across_at;
    double worst = 0;
    for (std::size_t k = 0; k < out.control_points.size() && k < control_points.size(); ++k) {
      const TranslatedControlPoint& cp = out.control_points[k];
      if (cp.missed) continue;
      geom::Vec3 m = w.translation ? w.axis : w.axis.cross(cp.registered - out.icp.conditioning.centre);
      if (!(m.norm() > 1e-9)) continue;
      m.normalize();
      geom::Vec3 t = out.icp.T_scan_cad.linear() * control_points[k].q;
      t -= t.dot(cp.u) * cp.u;
      if (t.norm() > 1e-9) m -= m.dot(t.normalized()) * t.normalized();
      m -= m.dot(cp.u) * cp.u;
      if (m.norm() > worst) worst = m.norm(), across_at = k;
    }
    if (across_at && worst > kAcrossShare) {
      const std::string message = "control point " + std::to_string(*across_at) + ": the scan does not fix the " +
                                  w.description + ", which moves it across the seam";
      // An error without any information is reported as 1e6 mm: JSON has no infinity.
      out.verdict.reasons.push_back({ReasonCode::unconstrained, across_at, std::min(w.expected_error_mm, 1e6),
                                     options.icp.weak_direction_mm, message});
      out.verdict.verdict = Verdict::flagged;
      continue;
    }
    out.verdict.notes.push_back({"unconstrained", "the scan does not fix the " + w.description +
                                                      (options.icp.freeze_weak_directions
                                                           ? ": the part keeps its nominal placement there"
                                                           : "")});
  }
  if (const double tolerance = options.verdict.max_face_offset_mm; registered && tolerance > 0) {
    const std::size_t min_samples = std::max<std::size_t>(kMinFaceSamples, out.residuals.used / 50);
    for (const detail::FaceOffset& f : detail::face_offsets(cad_sample, out.residuals.offset_mm, kMinSmallFaceSamples)) {
      // A small face (a block's side, a plate's edge) counts where its points agree: their
      // scatter within the tolerance and their median known to a tenth of it (the median's
      // standard error, 1.2533·σ/√n).
      const bool well_measured =
          f.spread_mm <= tolerance &&
          kMedianStandardError * f.spread_mm / std::sqrt(static_cast<double>(f.samples)) <= 0.1 * tolerance;
      if (f.samples < min_samples && !well_measured) continue;
      if (!(std::abs(f.offset_mm) > tolerance)) continue;
      const geom::Vec3 n = out.icp.T_scan_cad.linear() * f.normal, c = out.icp.T_scan_cad * f.centre;
      // A face that faces along a direction the scan does not fix (a block's end face, seen by a
      // handful of the pose's pairs, along a seam) is off by where the pose rests along it: that
      // says nothing of the part's shape.
      if (std::any_of(out.icp.conditioning.weak.begin(), out.icp.conditioning.weak.end(),
                      [&](const WeakDirection& w) { return w.translation && std::abs(w.axis.dot(n)) > kAlongWeakCos; }))
        continue;
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "the CAD's face with normal [%.3f, %.3f, %.3f] about [%.1f, %.1f, %.1f] (%zu samples) lies %.3f mm %s the "
                    "scan, more than %.3f mm, where the pose fits the rest: the part is not the CAD's shape there",
                    n.x(), n.y(), n.z(), c.x(), c.y(), c.z(), f.samples, std::abs(f.offset_mm),
                    f.offset_mm > 0 ? "inside" : "outside", tolerance);
      out.verdict.reasons.push_back({ReasonCode::face_offset, std::nullopt, std::abs(f.offset_mm),
                                     tolerance, buf});
      out.verdict.verdict = Verdict::flagged;
    }
  }
  out.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace seampath::registration
