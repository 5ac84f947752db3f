#include "seampath/workpiece/joints.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "seampath/geometry/primitives.hpp"

namespace seampath::workpiece {
namespace {

using geom::Vec3;

// The second plate moved: shifted by `shift` (a vector), then turned by tilt_deg about the seam
// line through `pivot` (sign chosen by the caller's `axis`).
geom::TriangleMesh deformed(geom::TriangleMesh plate, const JointOptions& o, const Vec3& shift, const Vec3& pivot,
                            const Vec3& axis) {
  Eigen::Isometry3d T = Eigen::Translation3d(shift) * Eigen::Translation3d(pivot) *
                        Eigen::AngleAxisd(o.tilt_deg * M_PI / 180, axis) * Eigen::Translation3d(-pivot);
  return geom::transformed(std::move(plate), T);
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::tee: return "tee";
    case JointType::lap: return "lap";
    case JointType::outside_corner: return "outside corner";
    case JointType::butt: return "butt";
  }
  return "?";
}

Joint make_joint(const JointOptions& o) {
  const double L = o.length, hw = 0.5 * o.width, t = o.thickness;
  const Vec3 X = Vec3::UnitX();
  Joint j;
  geom::TriangleMesh first, second;
  Vec3 shift = Vec3::Zero(), block_min = Vec3::Zero();
  switch (o.type) {
    case JointType::tee: {
      first = geom::box_mesh({0, -hw, 0}, {L, hw, t});
      second = geom::box_mesh({0, -0.5 * t, t}, {L, 0.5 * t, t + o.web_height});
      j.seam_origin = Vec3(0, 0.5 * t, t);
      j.approach_out = Vec3(0, 1, 1).normalized();
      shift = Vec3(0, o.shift_mm, 0);
      block_min = Vec3(200, 55, t);
      // The web leans over the seam side (towards +y) about its foot there.
      second = deformed(std::move(second), o, shift, j.seam_origin, -X);
      break;
    }
    case JointType::lap: {
      first = geom::box_mesh({0, -hw, 0}, {L, hw, t});
      second = geom::box_mesh({0, -hw, t}, {L, 0, 2 * t});
      j.seam_origin = Vec3(0, 0, t);
      j.approach_out = Vec3(0, 1, 1).normalized();
      shift = Vec3(0, o.shift_mm, 0);
      block_min = Vec3(200, 55, t);
      // The upper plate lifts off the lower one away from the seam (a lap not pressed down).
      second = deformed(std::move(second), o, shift, j.seam_origin, -X);
      break;
    }
    case JointType::outside_corner: {
      // Horizontal plate y ∈ [0, width − t] on top of the vertical one y ∈ [−t, 0]; the flush
      // top z = 0 and the outer face y = −t meet at the convex edge y = −t, z = 0.
      first = geom::box_mesh({0, 0, -t}, {L, o.width - t, 0});
      second = geom::box_mesh({0, -t, -o.width}, {L, 0, 0});
      j.seam_origin = Vec3(0, -t, 0);
      j.approach_out = Vec3(0, -1, 1).normalized();
      j.open_side = -Vec3::UnitY();
      shift = Vec3(0, -o.shift_mm, 0);
      block_min = Vec3(200, 60, 0);
      second = deformed(std::move(second), o, shift, j.seam_origin, X);
      break;
    }
    case JointType::butt: {
      first = geom::box_mesh({0, -hw, 0}, {L, -0.5 * o.gap, t});
      second = geom::box_mesh({0, 0.5 * o.gap, 0}, {L, hw, t});
      j.seam_origin = Vec3(0, 0, t);
      j.approach_out = Vec3::UnitZ();
      shift = Vec3(0, o.shift_mm, 0);
      block_min = Vec3(200, 55, t);
      // The second plate sags about its edge at the gap.
      second = deformed(std::move(second), o, shift, Vec3(0, 0.5 * o.gap, t), -X);
      break;
    }
  }
  j.mesh = geom::merged(first, second);
  if (o.locating_block) j.mesh = geom::merged(j.mesh, geom::box_mesh(block_min, block_min + Vec3(40, 40, 30)));
  return j;
}

geom::Vec3 pick_target(const Joint& joint, const JointOptions& o, double x) {
  geom::Vec3 p = joint.seam_origin + x * Vec3::UnitX();
  if (o.type == JointType::butt) p.y() -= 0.5 * o.gap + 0.25;
  return p;
}

}  // namespace seampath::workpiece
