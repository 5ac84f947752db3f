// The ICP loop (paper §5): validate, sort and subsample the sample spatially (icp_inputs.cpp),
// then iterate correspondences → robust weights → one update until the step, the RMSE change, a
// cycle of poses or the iteration budget says stop (icp_iterate.cpp).
// A final correspondence pass at the returned pose gives fitness, RMSE and conditioning.
#include "seampath/registration/icp.hpp"

#include <cmath>
#include <cstdio>

#include "icp_internal.hpp"

namespace seampath::registration {
namespace {

using detail::Clock;
using detail::ms_since;

// IcpResult::stop_message for a result whose stop, iterations and fitness are set.
std::string describe_stop(const IcpResult& res, const detail::IcpCycle& cycle, const IcpOptions& options) {
  const double gate = options.max_correspondence_mm;
  char buf[256];
  switch (res.stop) {
    case StopReason::transform_converged:
      if (cycle.length > 0)
        std::snprintf(buf, sizeof buf,
                      "converged: after %d iterations the pose cycled through %zu poses within %.3g° and %.3g mm of "
                      "their mean (the pairs flip between as many sets); the mean is returned",
                      res.iterations, cycle.length, cycle.spread[0], cycle.spread[1]);
      else
        std::snprintf(buf, sizeof buf, "converged: last step < %g° and < %g mm after %d iterations",
                      options.rotation_epsilon_deg, options.translation_epsilon_mm, res.iterations);
      break;
    case StopReason::rmse_converged:
      std::snprintf(buf, sizeof buf, "converged: relative RMSE change < %g after %d iterations",
                    options.relative_rmse_epsilon, res.iterations);
      break;
    case StopReason::max_iterations:
      std::snprintf(buf, sizeof buf, "did not converge within %d iterations", options.max_iterations);
      break;
    case StopReason::no_overlap:
      std::snprintf(buf, sizeof buf, "no overlap: no CAD sample point has scan surface within %g mm", gate);
      break;
    case StopReason::degenerate:
      std::snprintf(buf, sizeof buf, "degenerate: the correspondences do not determine a pose");
      break;
  }
  return buf;
}

// IcpResult::warnings: weak directions, low fitness.
std::vector<std::string> result_warnings(const IcpResult& res, const IcpOptions& options) {
  std::vector<std::string> warnings;
  for (const auto& w : res.conditioning.weak)
    warnings.push_back("weakly constrained: " + w.description + ": the scan constrains the pose only weakly along it");
  if (res.stop != StopReason::no_overlap && res.fitness < 0.3) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "low fitness: only %.0f%% of the CAD sample has scan surface within %g mm",
                  100 * res.fitness, options.max_correspondence_mm);
    warnings.emplace_back(buf);
  }
  return warnings;
}

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::transform_converged: return "transform_converged";
    case StopReason::rmse_converged: return "rmse_converged";
    case StopReason::max_iterations: return "max_iterations";
    case StopReason::no_overlap: return "no_overlap";
    case StopReason::degenerate: return "degenerate";
  }
  return "unknown";
}

tl::expected<IcpResult, Error> register_icp(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                            const Eigen::Isometry3d& T_init, const IcpOptions& options) {
  const auto t0 = Clock::now();
  if (auto ok = detail::validate_icp_inputs(cad_sample, scan, T_init, options); !ok) return tl::unexpected(ok.error());
  const detail::IcpSample sample = detail::subsample_for_icp(cad_sample, options.sample_points);

  IcpResult res;
  res.sample_points = sample.points.size();
  res.timing.setup_ms = ms_since(t0);
  detail::Correspondences c;
  const detail::IcpIterations run = detail::iterate_icp(sample, scan, T_init, options, c, res.timing);
  res.iterations = run.iterations;
  res.stop = run.stop;
  Eigen::Isometry3d T = run.T;
  // Re-orthonormalise: many small updates accumulate rounding in R.
  const Eigen::Quaterniond q(T.linear());
  T.linear() = q.normalized().toRotationMatrix();
  res.T_scan_cad = T;
  res.converged = res.stop == StopReason::transform_converged || res.stop == StopReason::rmse_converged;

  const auto tc = Clock::now();
  detail::find_correspondences(sample.points, sample.normals, T, scan, options.max_correspondence_mm,
                               std::cos(options.max_normal_angle_deg * M_PI / 180), detail::pairs_on_cad_plane(options),
                               options.threads, c);
  res.timing.correspondences_ms += ms_since(tc);
  res.correspondences = c.count;
  res.fitness = static_cast<double>(c.count) / static_cast<double>(sample.points.size());
  res.rmse_mm = detail::rmse_of(c);
  if (c.count == 0) {
    res.stop = StopReason::no_overlap;
    res.converged = false;
  } else {
    detail::robust_weights(c, options);
    detail::WeakThresholds weak = detail::weak_thresholds(options);
    weak.settled = true;  // the pose found: where its agreeing pairs would still move it, it is not fixed
    res.conditioning = detail::conditioning_of(c, weak);
  }
  res.stop_message = describe_stop(res, run.cycle, options);
  res.warnings = result_warnings(res, options);
  res.timing.total_ms = ms_since(t0);
  return res;
}

}  // namespace seampath::registration
