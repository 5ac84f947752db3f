#pragma once
// Paper §6: local RMSE over the control points (translated vs registered) and the go/no-go
// verdict: proceed only if the global and local RMSE are within their thresholds and every
// control point was found and translated within the correction cap.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "seampath/registration/control_points.hpp"

namespace seampath::registration {

struct VerdictOptions {
  double global_rmse_mm = 0.5;
  double local_rmse_mm = 0.5;
  double max_correction_mm = 5;  // a control point moved further is not trusted
  // A measured control point whose place the scan's noise leaves more uncertain than this across
  // the seam (1σ, TranslatedControlPoint::uncertainty_mm) is not trusted; 0: no check. On the
  // view sweep's stripe scans the error across the seam over this σ is distributed as a 2-D
  // Gaussian's (Rayleigh: 13 % beyond 2σ, 1 % beyond 3σ, docs/view-sweep.md), so 0.06 mm puts
  // the 0.2 mm at 3.3σ: 0.4 % of the points at the limit beyond it (0.07 left 1.7 %,
  // and one point of the sweep's tests 0.27 mm off at a claimed 0.068).
  double max_uncertainty_mm = 0.06;
  // A planar face of the CAD sample (at least 100 samples and 2 % of those matched) whose
  // median offset from the scan exceeds this while the pose fits the rest is not where the CAD
  // has it (a plate welded off its place); 0: no check.
  double max_face_offset_mm = 0.3;
};

enum class Verdict { proceed, flagged };
enum class ReasonCode {
  global_rmse,       // global RMSE above its threshold
  local_rmse,        // local RMSE above its threshold
  correction_cap,    // one control point moved more than max_correction_mm
  missed,            // one control point's line crossed no scan surface
  no_control_points,
  not_registered,    // global RMSE not finite (registration found no overlap)
  unconstrained,     // the scan does not fix the pose in a direction that moves control points across the seam
  uncertain,         // the scan's noise leaves one control point's place uncertain beyond max_uncertainty_mm
  face_offset,       // a face of the CAD lies off the scan by more than max_face_offset_mm
};
const char* to_string(Verdict verdict);
const char* to_string(ReasonCode code);

struct VerdictReason {
  ReasonCode code;
  std::optional<std::size_t> control_point;  // index, for correction_cap and missed
  double value = 0;  // the measured figure (mm); 0 for missed / no_control_points
  double limit = 0;  // the threshold it broke
  std::string message;
};

// What the operator should know without holding the weld back: a direction of the pose that the
// scan does not fix (the part kept at its nominal placement there, e.g. along a straight seam
// with no feature across it).
struct VerdictNote {
  std::string code;     // "unconstrained"
  std::string message;
};

struct VerdictResult {
  Verdict verdict = Verdict::flagged;
  std::vector<VerdictNote> notes;
  double global_rmse_mm = 0;
  double local_rmse_mm = 0;  // sqrt(mean deviation²) over the control points that were not missed
  std::vector<VerdictReason> reasons;  // empty iff proceed
};

// A missed point's message says why (TranslatedControlPoint::miss_reason: what the scan lacked
// there, or, set by verify(), why the scanner could not see it).
VerdictResult decide(double global_rmse_mm, std::span<const TranslatedControlPoint> points,
                     const VerdictOptions& options = {});

// The message of a control point that the scanner could not see, from the cad service's visible
// step state ("occluded" → "occluded from the camera", "shadowed", "out_of_range",
// "outside_view"); empty for "visible" or an unknown state.
std::string unseen_reason(const std::string& visibility);

}  // namespace seampath::registration
