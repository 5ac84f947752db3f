#pragma once
// Private: the pieces of register_icp (inputs, iterations) and of one ICP iteration, shared by
// icp.cpp, icp_inputs.cpp, icp_iterate.cpp, icp_correspond.cpp, icp_solvers.cpp and conditioning.cpp.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/registration/icp.hpp"

namespace seampath::registration::detail {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Index-aligned with the (spatially sorted) sample; entries with valid == 0 are not pairs.
struct Correspondences {
  std::vector<geom::Vec3> p;   // T·x
  std::vector<geom::Vec3> q;   // its point on the scanned surface
  std::vector<geom::Vec3> np;  // R·n_x (zero when the sample has no normals)
  std::vector<geom::Vec3> nq;  // scan normal at q
  std::vector<double> d;       // |p − q|
  std::vector<std::uint8_t> valid;
  std::vector<double> w;       // robust weight (set by robust_weights)
  std::size_t count = 0;
};

// Morton (Z-order) permutation of the points: neighbouring queries then walk the same k-d tree
// and BVH nodes, which keeps them in cache.
std::vector<std::size_t> spatial_order(const std::vector<geom::Vec3>& pts);

// Each point moved by T and paired with the scan (ScanSurface::closest_tangent); with
// cad_plane (and normals) the pair's plane is the point's own: q the foot of the scan point on
// it, nq its normal.
void find_correspondences(const std::vector<geom::Vec3>& pts, const std::vector<geom::Vec3>& normals,
                          const Eigen::Isometry3d& T, const ScanSurface& scan, double gate_mm, double min_normal_cos,
                          bool cad_plane, unsigned threads, Correspondences& out);
// Whether options ask for pairs on the CAD's plane (point_to_plane with PairPlane::cad).
inline bool pairs_on_cad_plane(const IcpOptions& o) {
  return o.method == IcpMethod::point_to_plane && o.plane == PairPlane::cad;
}

double rmse_of(const Correspondences& c);
// Fills c.w from the kernel; returns the scale used.
double robust_weights(Correspondences& c, const IcpOptions& o);

// One update ΔT (applied on the left: T ← ΔT·T), or nullopt when the system is singular. The
// linear objectives get no update along directions with λ < max(1e-3, null_ratio) × λmax.
std::optional<Eigen::Isometry3d> solve_step(const Correspondences& c, IcpMethod method, unsigned threads,
                                           double null_ratio = 0);

// A direction is weak where its expected error exceeds mm (a rotation: mm of motion at the
// sample's length scale) or its λ/λmax is below ratio.
struct WeakThresholds {
  double mm = 0.1;
  double ratio = 0;
  bool settled = false;  // also weak: a direction the pairs would still move the pose along (final pass only)
};
inline WeakThresholds weak_thresholds(const IcpOptions& o) { return {o.weak_direction_mm, o.weak_direction_ratio}; }
Conditioning conditioning_of(const Correspondences& c, const WeakThresholds& weak);

// The step without its components along cond's weak directions (twist about cond.centre, the
// rotation scaled by cond.length_scale_mm as in the conditioning matrix).
Eigen::Isometry3d without_weak_directions(const Eigen::Isometry3d& step, const Conditioning& cond);

// register_icp's checks of its inputs: options, points, normals, T_init, units.
tl::expected<void, Error> validate_icp_inputs(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                              const Eigen::Isometry3d& T_init, const IcpOptions& options);

// The points ICP iterates on: the sample in Morton order, every k-th where it holds more than
// sample_points (0: all), a spatially uniform subsample; normals (where the sample has them) unit.
struct IcpSample {
  std::vector<geom::Vec3> points;
  std::vector<geom::Vec3> normals;  // empty, or one per point
};
IcpSample subsample_for_icp(const geom::PointCloud& cad_sample, std::size_t sample_points);

struct IcpCycle {
  std::size_t length = 0;          // > 0: stopped in a cycle of this many poses …
  std::array<double, 2> spread{};  // … at most this far (°, mm) from their mean
};

// What the iterations end with: the pose (the cycle's mean where the pose cycled; not yet
// re-orthonormalised), the updates applied and why they stopped.
struct IcpIterations {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int iterations = 0;
  StopReason stop = StopReason::max_iterations;
  IcpCycle cycle;
};

// Iterates from T_init until a StopReason; adds the time spent to timing.correspondences_ms and
// timing.solve_ms. `c` holds the correspondences of the last pass.
IcpIterations iterate_icp(const IcpSample& sample, const ScanSurface& scan, const Eigen::Isometry3d& T_init,
                          const IcpOptions& options, Correspondences& c, IcpTiming& timing);

}  // namespace seampath::registration::detail
