#pragma once
// The view sweep of issue 15: a joint (workpiece::JointOptions) placed off nominal, scanned by
// the stripe scanner from one or more views given as elevation above the base plate, azimuth
// about the seam's open side and the angle at which the stripes cross the seam, decoded, and
// verified by the same core calls, in the same order and with the same defaults, as a job of the
// orchestrator (load → pick → path → visible → decode per view → merge → verify). Each control
// point's translated position is compared with where its pick target really is.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/scan/scanner_model.hpp"
#include "seampath/workpiece/joints.hpp"

namespace seampath::sweep {

struct ScanView {
  double elevation_deg = 45;  // of the scanner's line of sight above the base plate
  double azimuth_deg = 0;     // about the vertical, from the seam's open side towards +x (along it)
  double stripe_deg = 90;     // angle between the stripes and the seam on the part
};

struct SweepCase {
  workpiece::JointOptions joint;
  std::vector<ScanView> views = std::vector<ScanView>(1);  // one default view
  double noise_sigma = 2;     // grey levels
  double offset_deg = 1;      // the real part: turned this far about a random axis through the seam's middle …
  double offset_mm = 2.5;     // … and moved this far in a random direction
  std::uint64_t seed = 1;     // the axis, the direction and the image noise
  bool online = false;        // no CAD: pick on the scan, nothing registered
  int control_points = 7;     // along the seam, 30 mm from each end
};

struct PointOutcome {
  bool missed = true;
  std::string reason;          // why it was missed (empty when measured)
  double across_mm = 0;        // distance across the seam from the true target
  double along_mm = 0;         // signed, along the seam
  double uncertainty_mm = 0;   // the method's own 1σ across the seam (verify)
  std::string how;             // how it was measured: seam / plane / model faces, offset and lateral (diagnostics)
  // The truth, apart from the method: the real part's seam point there is seen by a camera and
  // lit by its projector (ray casts on the real part at its true pose; online: the first view).
  bool seen = false;
};

struct CaseOutcome {
  std::string verdict;         // proceed / flagged; "failed" when a step refused the input
  std::string failure;         // the step's error when failed
  double global_rmse_mm = 0, local_rmse_mm = 0;
  std::vector<PointOutcome> points;
  std::vector<std::string> reasons;  // the verdict's reasons
  std::vector<std::string> notes;    // the verdict's notes (e.g. a direction the scan does not fix)
  bool along_constrained = true;     // no unconstrained translation along the seam was reported
  std::size_t decoded_points = 0;
  // Decoded points whose stripe index is not the one the simulator lit their pixel with (a wrong
  // index puts a point tens of mm off), and the decoder's links dropped as contradictions.
  std::size_t misindexed_points = 0;
  int links_dropped = 0;
  double pose_error_deg = 0, pose_error_mm = 0;  // registered vs true pose (offline)
  std::string residuals;       // the global residuals' statistics, in words
  int icp_iterations = 0;
  std::string icp_stop;        // why ICP stopped
  double job_ms = 0;           // pick … verify, without the simulation
  [[nodiscard]] double coverage() const;    // share of control points measured
  [[nodiscard]] double max_across_mm() const;
  [[nodiscard]] double max_along_mm() const;
  [[nodiscard]] std::size_t seen() const;   // control points the truth says are seen
  // A point seen was missed, or one unseen was measured.
  [[nodiscard]] bool seen_mismatch() const;
  // Every point seen is measured and every point unseen is missed (never a guess), the points
  // measured within across_mm (and along_mm, where the case constrains that direction).
  [[nodiscard]] bool measured_where_seen(double across_mm, double along_mm) const;
};

// The scanner of the trials: Ds 50, Dp 600, W 20, P 1/2000, 1280 × 1024, depth range
// 505–700 mm, stripe indices −8 … 14 (every stripe that can reach the image in that range).
scan::Calibration sweep_calibration();

// base ← scanner for a view of the seam's middle at the middle of the depth range.
Eigen::Isometry3d scanner_pose(const workpiece::Joint& joint, const workpiece::JointOptions& options,
                               const Eigen::Isometry3d& T_base_part, const ScanView& view,
                               const scan::Calibration& calibration);

CaseOutcome run_case(const SweepCase& c);

}  // namespace seampath::sweep
