// Steps 1–5 chained; each step's errors pass through unchanged.
#include "seampath/registration/verify.hpp"

#include <chrono>
#include <limits>

namespace seampath::registration {

tl::expected<VerifyResult, Error> verify(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                         std::span<const path::ControlPointFrames> control_points,
                                         const Eigen::Isometry3d& T_init, const VerifyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  VerifyResult out;
  auto icp = register_icp(cad_sample, scan, T_init, options.icp);
  if (!icp) return tl::unexpected(icp.error());
  out.icp = std::move(*icp);
  const double gate = options.residual_gate_mm > 0 ? options.residual_gate_mm : options.icp.max_correspondence_mm;
  auto residuals = surface_residuals(cad_sample.points, out.icp.T_scan_cad, scan, {gate, options.icp.threads});
  if (!residuals) return tl::unexpected(residuals.error());
  out.residuals = std::move(*residuals);
  auto moved = translate_control_points(control_points, out.icp.T_scan_cad, scan, options.control_points);
  if (!moved) return tl::unexpected(moved.error());
  out.control_points = std::move(*moved);
  const bool registered = out.icp.stop != StopReason::no_overlap && out.residuals.used > 0;
  out.verdict = decide(registered ? out.residuals.stats.rmse_mm : std::numeric_limits<double>::quiet_NaN(),
                       out.control_points, options.verdict, options.control_point_visibility);
  for (const WeakDirection& w : out.icp.conditioning.weak)
    out.verdict.notes.push_back({"unconstrained", "the scan does not fix the " + w.description +
                                                      (options.icp.freeze_weak_directions
                                                           ? ": the part keeps its nominal placement there"
                                                           : "")});
  out.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace seampath::registration
