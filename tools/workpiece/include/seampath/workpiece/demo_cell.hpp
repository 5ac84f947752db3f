#pragma once
// The cell of the sample job (issue 7): where the T-joint is meant to be (its nominal pose in the
// base frame, as a CAD library part), where it really is (off nominal by a known transform), the
// robot pose and hand–eye of one stripe scan looking into the +y seam at 45° (both plates seen,
// every stripe crossing the joint), the scanner's calibration, and pick rays along the seam.
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/scan/scanner_model.hpp"
#include "seampath/workpiece/tjoint.hpp"

namespace seampath::workpiece {

struct PickRay {
  geom::Vec3 origin, direction;  // base frame; direction unit
};

struct DemoCell {
  TJointOptions part;                  // the real part (deformed for the flagged run)
  scan::Calibration calibration;       // the example scanner, its pattern narrowed onto the part
  Eigen::Isometry3d T_base_nominal;    // base ← part: the CAD's nominal placement
  Eigen::Isometry3d T_base_true;       // base ← part: where the part really lies
  Eigen::Isometry3d robot_pose;        // base ← tool at capture
  Eigen::Isometry3d hand_eye;          // tool ← scanner
  std::vector<PickRay> picks;          // onto the nominal seam at x = 40, 100, 160 mm
  // The seam points where they really are (base): the answer the job must find for each pick
  // (on the nominal part: T_true · seam point).
  std::vector<geom::Vec3> true_seam_points;
};

// deformed: the web skewed 2° on the flange (see TJointOptions::web_skew_deg).
DemoCell tjoint_demo_cell(bool deformed);

// The cell as JSON for scripts: calibration, poses ({"position","quaternion"}), picks, truth.
nlohmann::json to_json(const DemoCell& cell);

}  // namespace seampath::workpiece
