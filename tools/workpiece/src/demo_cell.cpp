#include "seampath/workpiece/demo_cell.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/scan/simulator.hpp"

namespace seampath::workpiece {
namespace {

double deg(double d) { return d * M_PI / 180; }

// Scanner frame S (DESIGN.md §4) ← part: the seam (part x) runs along S's z, so it stands
// vertical on the image and every stripe crosses it; the corner's bisector (0, 1, 1)/√2 points
// at the scanner (+x of S), so the flange and the web face it at ±45°. The seam's x = 0 end
// sits at d = 450 mm, z = 60 mm in S.
Eigen::Isometry3d scanner_from_part(const TJointOptions& o) {
  const double r = std::sqrt(0.5);
  Eigen::Matrix3d R;
  R.col(0) = geom::Vec3(0, 0, 1);   // part x (along the seam)
  R.col(1) = geom::Vec3(r, -r, 0);  // part y (across the flange)
  R.col(2) = geom::Vec3(r, r, 0);   // part z (up the web)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = geom::Vec3(-50, 0, 60) - R * tjoint_seam_point(o, 0);
  return T;
}

}  // namespace

DemoCell tjoint_demo_cell(bool deformed) {
  DemoCell cell;
  if (deformed) cell.part.web_skew_deg = 2;
  const TJointOptions nominal;
  scan::Calibration& c = cell.calibration = scan::example_calibration();
  // The pattern's two ends fall on the part (z = 4n mm at d = 400): they anchor the indexing.
  c.n_min = 20, c.n_max = 60;
  c.depth_range_mm = {330, 480};

  // The part on the table 600 mm in front of the robot, turned 30° about the vertical.
  cell.T_base_nominal = Eigen::Translation3d(600, -100, 0) * Eigen::AngleAxisd(deg(30), geom::Vec3::UnitZ());
  // The real part: turned 1° about the seam's own direction (through the seam's middle) and
  // 2.5 mm off across the seam. Nothing along it: two plates meeting at a straight seam do not
  // show where along the seam the part lies, so registration reports that direction as
  // unconstrained and keeps the nominal there (and a rotation about any axis not parallel to the
  // seam would move the part along the seam somewhere, by about angle × lever arm).
  const geom::Vec3 mid = cell.T_base_nominal * tjoint_seam_point(nominal, 100);
  const geom::Vec3 along = cell.T_base_nominal.linear() * geom::Vec3::UnitX();
  Eigen::Isometry3d delta = Eigen::Translation3d(mid) * Eigen::AngleAxisd(deg(1), along) * Eigen::Translation3d(-mid);
  const geom::Vec3 shift(1.5, -2.0, 0.0);
  delta.pretranslate(shift - shift.dot(along) * along);
  cell.T_base_true = delta * cell.T_base_nominal;

  // One capture from where the nominal part sits at scanner_from_part in S.
  const Eigen::Isometry3d T_base_S = cell.T_base_nominal * scanner_from_part(nominal).inverse();
  cell.hand_eye = Eigen::Translation3d(0, 40, 120) * Eigen::AngleAxisd(deg(90), geom::Vec3::UnitY());
  cell.robot_pose = T_base_S * cell.hand_eye.inverse();

  const geom::Vec3 b = cell.T_base_nominal.linear() * tjoint_seam_bisector();
  for (double x : {40.0, 100.0, 160.0}) {
    const geom::Vec3 p = cell.T_base_nominal * tjoint_seam_point(nominal, x);
    cell.picks.push_back({p + 80 * b, -b});
    cell.true_seam_points.push_back(cell.T_base_true * tjoint_seam_point(cell.part, x));
  }
  return cell;
}

nlohmann::json to_json(const DemoCell& cell) {
  const scan::Calibration& c = cell.calibration;
  nlohmann::json picks = nlohmann::json::array(), truth = nlohmann::json::array();
  for (const PickRay& r : cell.picks) picks.push_back({{"origin", geom::encode_point(r.origin)}, {"direction", geom::encode_point(r.direction)}});
  for (const geom::Vec3& p : cell.true_seam_points) truth.push_back(geom::encode_point(p));
  return {{"calibration", {{"Ds", c.Ds}, {"Dp", c.Dp}, {"W", c.W}, {"P", c.P}, {"v0", c.v0}, {"h0", c.h0},
                           {"width", c.width}, {"height", c.height}, {"n_min", c.n_min}, {"n_max", c.n_max},
                           {"depth_range_mm", {c.depth_range_mm[0], c.depth_range_mm[1]}}}},
          {"nominal_pose", geom::encode_pose(cell.T_base_nominal)},
          {"true_pose", geom::encode_pose(cell.T_base_true)},
          {"robot_pose", geom::encode_pose(cell.robot_pose)},
          {"hand_eye", geom::encode_pose(cell.hand_eye)},
          {"rays", picks},
          {"true_seam_points", truth}};
}

}  // namespace seampath::workpiece
