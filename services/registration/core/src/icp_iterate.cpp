// The ICP iterations (paper §5): correspondences → robust weights → one update, until the step,
// the RMSE change, a cycle of poses or the iteration budget says stop.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "icp_internal.hpp"

namespace seampath::registration::detail {
namespace {

// ICP's pose can end in a cycle rather than at a fixed point: a few pairs switch plane (an edge,
// a border) at each step and flip back m steps later. The cycle is found by the pose coming back
// within the step epsilons of one of the last kCycleMax.
constexpr std::size_t kCycleMax = 16;

// m > 0: T is back where it was m updates ago (history.back() is the pose one update ago).
std::size_t cycle_length(const std::vector<Eigen::Isometry3d>& history, const Eigen::Isometry3d& T, const IcpOptions& o) {
  for (std::size_t m = 2; m <= history.size(); ++m) {
    const auto [deg, mm] = pose_difference(history[history.size() - m], T);
    if (deg < o.rotation_epsilon_deg && mm < o.translation_epsilon_mm) return m;
  }
  return 0;
}

// The m poses of the cycle that T closes: the last m − 1 of history, then T.
std::vector<Eigen::Isometry3d> cycle_poses(const std::vector<Eigen::Isometry3d>& history, std::size_t m,
                                           const Eigen::Isometry3d& T) {
  std::vector<Eigen::Isometry3d> poses(history.end() - static_cast<std::ptrdiff_t>(m - 1), history.end());
  poses.push_back(T);
  return poses;
}

// Mean translation and normalised sum of sign-aligned quaternions (exact enough for poses a few
// hundredths of a degree apart).
Eigen::Isometry3d mean_pose(const std::vector<Eigen::Isometry3d>& poses) {
  const Eigen::Quaterniond q0(poses.front().linear());
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  geom::Vec3 t = geom::Vec3::Zero();
  for (const auto& p : poses) {
    const Eigen::Quaterniond qi(p.linear());
    q += (qi.dot(q0) < 0 ? -1.0 : 1.0) * qi.coeffs();
    t += p.translation();
  }
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  m.translation() = t / static_cast<double>(poses.size());
  return m;
}

// How far (°, mm) the poses lie from `mean`, at most.
std::array<double, 2> spread_about(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Isometry3d& mean) {
  std::array<double, 2> spread{};
  for (const auto& p : poses) {
    const auto [deg, mm] = pose_difference(mean, p);
    spread = {std::max(spread[0], deg), std::max(spread[1], mm)};
  }
  return spread;
}

}  // namespace

IcpIterations iterate_icp(const IcpSample& sample, const ScanSurface& scan, const Eigen::Isometry3d& T_init,
                          const IcpOptions& options, Correspondences& c, IcpTiming& timing) {
  IcpIterations out;
  Eigen::Isometry3d& T = out.T;
  T = T_init;
  const double gate = options.max_correspondence_mm;
  double prev_rmse = -1;
  bool stopped = false;
  std::vector<Eigen::Isometry3d> history{T};  // the last kCycleMax poses, oldest first
  for (int it = 0; it < options.max_iterations && !stopped; ++it) {
    auto tc = Clock::now();
    find_correspondences(sample.points, sample.normals, T, scan, gate, /*every pair*/ -1, pairs_on_cad_plane(options),
                         options.threads, c);
    timing.correspondences_ms += ms_since(tc);
    if (c.count == 0) {
      out.stop = StopReason::no_overlap;
      stopped = true;
      break;
    }
    const double rmse = rmse_of(c);
    if (prev_rmse >= 0 && std::abs(prev_rmse - rmse) <= options.relative_rmse_epsilon * prev_rmse) {
      out.stop = StopReason::rmse_converged;
      stopped = true;
      break;
    }
    prev_rmse = rmse;
    tc = Clock::now();
    robust_weights(c, options);
    // Frozen weak directions: each step projected onto the well-constrained directions.
    auto step = solve_step(c, options.method, options.threads, options.weak_direction_ratio);
    if (step && options.freeze_weak_directions) {
      const Conditioning cond = conditioning_of(c, weak_thresholds(options));
      if (!cond.weak.empty()) step = without_weak_directions(*step, cond);
    }
    timing.solve_ms += ms_since(tc);
    if (!step) {
      out.stop = StopReason::degenerate;
      stopped = true;
      break;
    }
    T = *step * T;
    T.makeAffine();
    ++out.iterations;
    const double angle = Eigen::AngleAxisd(step->linear()).angle() * 180.0 / std::numbers::pi;
    if (angle < options.rotation_epsilon_deg && step->translation().norm() < options.translation_epsilon_mm) {
      out.stop = StopReason::transform_converged;
      stopped = true;
    } else if (const std::size_t m = cycle_length(history, T, options); m > 0) {
      // A cycle: the pairs flip through m sets (points near an edge or a border switching
      // plane) and the pose comes back to where it was m steps ago. Converged, at the mean of
      // the m poses of the cycle.
      const std::vector<Eigen::Isometry3d> poses = cycle_poses(history, m, T);
      T = mean_pose(poses);
      out.cycle = {m, spread_about(poses, T)};
      out.stop = StopReason::transform_converged;
      stopped = true;
    }
    history.push_back(T);
    if (history.size() > kCycleMax) history.erase(history.begin());
  }
  if (!stopped) out.stop = StopReason::max_iterations;
  return out;
}

}  // namespace seampath::registration::detail
