#include "plan.hpp"

#include "seampath/geometry/types.hpp"

namespace seampath::programs {

std::string Target::label() const {
  const char* role_name = role == Role::approach ? "approach" : role == Role::weld ? "weld" : "retreat";
  return role_name + std::to_string(control_point + 1);
}

std::vector<std::size_t> Plan::moved_targets() const {
  std::vector<std::size_t> out;
  for (const Move& m : moves) out.push_back(m.target);
  return out;
}

Eigen::Matrix3d tool_axes_matrix(const ToolAxes& axes) {
  const Eigen::Vector3d x = axes.x.sign * Eigen::Vector3d::Unit(axes.x.axis);
  const Eigen::Vector3d z = axes.z.sign * Eigen::Vector3d::Unit(axes.z.axis);
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;  // right-handed: y = z × x
  return R;
}

Plan build_plan(const ExportRequest& request) {
  const Settings& s = request.settings;
  const Eigen::Isometry3d T_wobj_base = s.work_object.frame.to_isometry().inverse();
  const Eigen::Matrix3d R_method_tcp = tool_axes_matrix(s.tool_axes);
  Plan plan;
  auto add = [&](const geom::Pose& pose, Role role, std::size_t k) {
    // T_wobj_tcp = T_wobj_base · T_base_method · T_method_tcp (the TCP sits on the method's origin).
    const Eigen::Isometry3d T = T_wobj_base * pose.to_isometry();
    Target t;
    t.role = role;
    t.control_point = k;
    t.position_mm = T.translation();
    t.rotation = geom::canonical_sign(Eigen::Quaterniond(T.linear() * R_method_tcp).normalized());
    plan.targets.push_back(t);
  };
  const std::size_t n = request.control_points.size();
  for (std::size_t k = 0; k < n; ++k) {
    add(request.control_points[k].approach, Role::approach, k);
    add(request.control_points[k].weld, Role::weld, k);
    add(request.control_points[k].retreat, Role::retreat, k);
  }
  // One seam through all control points: in at the first approach, out at the last retreat.
  const bool arc = s.process.has_value();
  plan.moves.push_back({0, true, SpeedKind::approach, ZoneKind::transit, ArcEvent::none});
  for (std::size_t k = 0; k < n; ++k) {
    Move m{3 * k + 1, false, k == 0 ? SpeedKind::approach : SpeedKind::weld, ZoneKind::weld, ArcEvent::none};
    if (k == 0 || k + 1 == n) m.zone = ZoneKind::fine;  // exact stop at the seam's start and end
    if (arc) m.arc = k == 0 ? ArcEvent::start : k + 1 == n ? ArcEvent::end : ArcEvent::on;
    plan.moves.push_back(m);
  }
  plan.moves.push_back({3 * (n - 1) + 2, false, SpeedKind::retreat, ZoneKind::fine, ArcEvent::none});
  return plan;
}

}  // namespace seampath::programs
