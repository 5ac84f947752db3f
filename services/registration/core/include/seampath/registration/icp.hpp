#pragma once
// Step 4 of the method (paper §5): ICP of the visible CAD sample onto the scanned surface,
// T_scan_cad maps CAD points onto the scan (DESIGN.md §2). Point-to-surface correspondences
// (ScanSurface), in parallel over spatially sorted sample points; gate + robust kernel; three
// objectives. "Did not converge" and "no overlap" are results, bad input is an Error.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/errors.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

enum class IcpMethod {
  point_to_point,  // paper eq. 10, closed form (weighted Kabsch/Umeyama), targets on the surface
  point_to_plane,  // linearised Gauss–Newton on n·(Rp + t − q), 6×6
  symmetric,       // paper eq. 9, Rusinkiewicz 2019: (Rp − R⁻¹q)·(n_p + n_q), needs sample normals
};
enum class RobustKernel { none, huber, tukey };
// Whose tangent plane a point-to-plane pair measures its distance on.
enum class PairPlane {
  cad,   // the CAD sample's (exact), through the scan point: n_cad·(R·p + t − q)
  scan,  // the scan point's normal (Chen & Medioni's pair as a cloud of estimated normals gives it)
};

struct IcpOptions {
  IcpMethod method = IcpMethod::point_to_plane;
  // point_to_plane's plane. The CAD's by default: its normals are exact, a scan's are estimates,
  // worst at the edges and steps that fix a seam's place (a stripe scan's grid normals there are
  // 30–45° off where the neighbouring stripe lies on another face), and those pairs pulled the
  // pose: a lap seen with stripes at 45° ended 0.32° off from its true pose, with the CAD's
  // plane 0.005°. The scan's normals still judge which pairs are compatible. Without sample
  // normals, the scan's plane.
  PairPlane plane = PairPlane::cad;
  int max_iterations = 50;
  double max_correspondence_mm = 10;  // gate: farther pairs are not correspondences
  // The final pass at the returned pose (fitness, RMSE, conditioning) counts no pair whose CAD
  // and scan normals differ more than this (180: no check): a CAD side face the scanner did not
  // see, paired with the top face's points beside its edge, would claim to fix the part's
  // sideways place. The iterations keep such pairs: on a real scan they hold a direction that
  // nothing else fixes near the nominal placement instead of letting it drift.
  double max_normal_angle_deg = 60;
  // Huber by default: Tukey gives zero weight to a consistent minority of pairs (the one face
  // that fixes a direction, while it is still a few mm off) and can stop short of the optimum.
  RobustKernel kernel = RobustKernel::huber;
  // Kernel scale; 0 = auto each iteration: 4.685 (Tukey) or 1.345 (Huber) × 1.4826 × MAD of the
  // residuals, never below min_kernel_scale_mm (so exact data does not collapse the scale).
  double kernel_scale_mm = 0;
  double min_kernel_scale_mm = 0.1;
  // Stop when one step moves less than both of these …
  double rotation_epsilon_deg = 1e-4;
  double translation_epsilon_mm = 1e-4;
  // … or the RMSE changes by less than this fraction between iterations.
  double relative_rmse_epsilon = 1e-6;
  std::size_t min_points = 10;         // fewer sample points → too_few_points
  double unit_ratio_limit = 100;       // extent ratio beyond which the units are suspect
  // Conditioning: a direction is weakly constrained where the scan's noise leaves an expected
  // error above weak_direction_mm along it (a rotation: in mm of motion at the sample's length
  // scale), or, if weak_direction_ratio > 0, where λ/λmax is below it (off by default: a
  // ratio to the strongest direction would call a small feature that does fix a direction weak).
  double weak_direction_mm = 0.25;
  double weak_direction_ratio = 0;
  // Degeneracy-aware updates (after Zhang, Kaess & Singh 2016): each step moves only along the
  // well-constrained directions (not weak, as above; never below λ/λmax 1e-3), so the
  // pose keeps its initial value (the nominal placement) along the weak ones instead of drifting
  // with noise and borders. Off by default.
  bool freeze_weak_directions = false;
  // ICP iterates on at most this many sample points (0: all): every k-th of the sample in
  // Morton order, a spatially uniform subsample (area-proportional, like the sample itself, so
  // the least-squares weighting and the conditioning keep their meaning). Six pose parameters
  // need far fewer pairs than a dense sample holds: the pose's noise falls as 1/√n, its bias
  // does not depend on n, and each iteration costs n queries. Fitness, RMSE and conditioning
  // are the subsample's (the global RMSE of residuals.hpp is the one over every point).
  std::size_t sample_points = 3000;
  unsigned threads = 0;                // 0 = one per core
};

enum class StopReason {
  transform_converged,  // the last step moved less than the rotation and translation epsilons
  rmse_converged,       // the relative RMSE change fell below its epsilon
  max_iterations,
  no_overlap,           // no sample point has a scan surface within the gate
  degenerate,           // the linear system could not be solved (e.g. < 3 distinct pairs)
};
const char* to_string(StopReason reason);

// One weak direction of the point-to-plane normal equations (eigenvector of the scaled 6×6).
struct WeakDirection {
  bool translation = false;  // true: the part may slide along `axis`; false: rotate about it
  geom::Vec3 axis = geom::Vec3::Zero();  // unit, base frame; a rotation axis passes through `centre`
  double ratio = 0;          // λ / λmax
  double expected_error_mm = 0;   // σ/√(Σw·λ): what the scan's noise leaves along it
  double expected_error_deg = 0;  // the same for a rotation, in degrees
  double support = 0;        // the effective number of pairs that say anything along it
  double unsettled_mm = 0;   // how far the pairs at the final pose would move it along it (one Gauss–Newton step)
  int index = 0;             // its column in Conditioning::eigenvectors
  std::string description;   // "translation along [1.000, 0.000, 0.000] (expected error 3.2 mm …)"
};

struct Conditioning {
  // Eigen-decomposition of Σ w·J·Jᵀ with J = [(p − c)×n / L; n], at the final pose: rotation
  // is scaled by the characteristic length L so that both halves are in millimetres.
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();  // ascending
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Zero();  // columns; [rot; trans]
  double ratio = 0;            // λmin / λmax
  double length_scale_mm = 0;  // L: RMS distance of the sample from its centroid
  double noise_mm = 0;         // σ: the pairs' weighted RMS distance (at least 0.02 mm)
  Eigen::Matrix<double, 6, 1> expected_error_mm = Eigen::Matrix<double, 6, 1>::Zero();  // per eigenvector
  // Per eigenvector, the effective number of pairs behind its information, (Σ w·a²)² / Σ w²·a⁴
  // with a = J·v: a direction only a handful of pairs see is not fixed, whatever σ/√(Σw·λ) says
  // (one pair on a plate's end face, itself a few mm off, "fixed" a slide along a seam).
  Eigen::Matrix<double, 6, 1> support = Eigen::Matrix<double, 6, 1>::Zero();
  // Per eigenvector, |v·b| / λ: how far one Gauss–Newton step on the final pass's pairs (those
  // whose normals agree) would move the pose along it, mm (a rotation: at length_scale_mm). A
  // direction those pairs would move by more than 0.1 mm and 3 × its expected error has not
  // settled: weak, whatever its information (pairs of the wrong surfaces held it short).
  Eigen::Matrix<double, 6, 1> unsettled_mm = Eigen::Matrix<double, 6, 1>::Zero();
  geom::Vec3 centre = geom::Vec3::Zero();
  std::vector<WeakDirection> weak;  // the weak ones (IcpOptions::weak_direction_mm), weakest first
};

struct IcpTiming {
  double setup_ms = 0;            // validation, spatial sort
  double correspondences_ms = 0;  // all iterations
  double solve_ms = 0;            // weights + normal equations + solve
  double total_ms = 0;
};

struct IcpResult {
  Eigen::Isometry3d T_scan_cad = Eigen::Isometry3d::Identity();
  bool converged = false;    // transform_converged or rmse_converged
  int iterations = 0;        // updates applied
  std::size_t sample_points = 0;  // the sample points ICP iterated on (at most IcpOptions::sample_points)
  StopReason stop = StopReason::max_iterations;
  std::string stop_message;
  std::size_t correspondences = 0;  // at the final pose, within the gate
  double fitness = 0;        // correspondences / sample_points
  double rmse_mm = 0;        // sqrt(mean d²) over those correspondences (point-to-surface d)
  Conditioning conditioning;
  IcpTiming timing;
  std::vector<std::string> warnings;  // weak directions, low fitness
};

// cad_sample: visible CAD surface (points; normals required for point_to_plane conditioning
// with the scan's normals and for symmetric). T_init: identity = the CAD at its nominal pose.
tl::expected<IcpResult, Error> register_icp(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                            const Eigen::Isometry3d& T_init = Eigen::Isometry3d::Identity(),
                                            const IcpOptions& options = {});

// Checks used by register_icp, public for the HTTP shell: R orthonormal within 1e-6, det = +1,
// last row (0 0 0 1), all finite.
tl::expected<void, Error> validate_rigid(const Eigen::Isometry3d& T, const std::string& field);

// Rotation angle (deg) and translation norm (mm) of A⁻¹·B: pose error in tests and reports.
std::array<double, 2> pose_difference(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B);

}  // namespace seampath::registration
