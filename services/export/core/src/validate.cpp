// Checks before anything is written (issue 6 point 4): finite numbers, unit quaternions, no two
// consecutive identical targets, names each requested language accepts.
#include <algorithm>
#include <cmath>
#include <set>

#include "names.hpp"
#include "plan.hpp"

namespace seampath::programs {
namespace {

using Error = std::optional<ExportError>;

Error fail(std::string pointer, std::string message) { return ExportError{std::move(pointer), std::move(message)}; }

Error check_pose(const geom::Pose& p, const std::string& at) {
  if (!p.position.allFinite()) return fail(at + "/position", "must hold finite numbers");
  if (!p.rotation.coeffs().allFinite()) return fail(at + "/quaternion", "must hold finite numbers");
  if (std::abs(p.rotation.norm() - 1.0) > kUnitQuaternionTolerance)
    return fail(at + "/quaternion", "must have unit norm (within 1e-6)");
  return std::nullopt;
}

bool same_target(const geom::Pose& a, const geom::Pose& b) {
  const Eigen::Quaterniond d = a.rotation.conjugate() * b.rotation;
  const double angle = 2 * std::atan2(d.vec().norm(), std::abs(d.w()));
  return (a.position - b.position).norm() < kSameTargetMm && angle < kSameTargetRad;
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

struct Name {
  std::string value, pointer;
};

bool wants(const ExportRequest& r, Format f) {
  return std::find(r.formats.begin(), r.formats.end(), f) != r.formats.end();
}

Error check_names(const ExportRequest& r) {
  const Settings& s = r.settings;
  std::vector<Name> names = {{s.program, "/settings/program"},
                             {s.module, "/settings/module"},
                             {s.tool.name, "/settings/tool/name"},
                             {s.work_object.name, "/settings/work_object/name"}};
  if (s.process) {
    names.push_back({s.process->seam_data, "/settings/process/seam_data"});
    names.push_back({s.process->weld_data, "/settings/process/weld_data"});
  }
  std::set<std::string> seen;
  for (const Name& n : names) {
    if (auto why = identifier_problem(n.value, kMaxRapidName)) return fail(n.pointer, *why);
    if (is_generated_name(n.value)) return fail(n.pointer, "'" + n.value + "' is a name the export generates");
    if (!seen.insert(upper(n.value)).second) return fail(n.pointer, "'" + n.value + "' names two things");
    if (wants(r, Format::rapid) && is_rapid_reserved(n.value))
      return fail(n.pointer, "'" + n.value + "' is a RAPID reserved word");
  }
  if (wants(r, Format::krl)) {  // program, tool and base frame become KRL names
    for (const Name& n : {names[0], names[2], names[3]}) {
      if (auto why = identifier_problem(n.value, kMaxKrlName)) return fail(n.pointer, "KRL: " + *why);
      if (is_krl_reserved(n.value)) return fail(n.pointer, "'" + n.value + "' is a KRL keyword");
    }
  }
  if (wants(r, Format::ls))
    if (auto why = identifier_problem(s.program, kMaxLsName)) return fail("/settings/program", "FANUC: " + *why);
  return std::nullopt;
}

Error check_settings(const Settings& s) {
  if (auto e = check_pose(s.tool.tcp, "/settings/tool/tcp")) return e;
  if (!positive(s.tool.mass_kg)) return fail("/settings/tool/mass_kg", "must be a positive number");
  if (!s.tool.cog_mm.allFinite()) return fail("/settings/tool/cog_mm", "must hold finite numbers");
  if (auto e = check_pose(s.work_object.frame, "/settings/work_object/frame")) return e;
  if (!positive(s.speeds.approach)) return fail("/settings/speeds_mm_s/approach", "must be a positive number");
  if (!positive(s.speeds.weld)) return fail("/settings/speeds_mm_s/weld", "must be a positive number");
  if (!positive(s.speeds.retreat)) return fail("/settings/speeds_mm_s/retreat", "must be a positive number");
  if (s.joint_speed_percent < 1 || s.joint_speed_percent > 100)
    return fail("/settings/joint_speed_percent", "must be in [1, 100]");
  const Blending& b = s.blending;
  if (!std::isfinite(b.weld_mm) || b.weld_mm < 0) return fail("/settings/blending/weld_mm", "must be ≥ 0");
  if (!std::isfinite(b.transit_mm) || b.transit_mm < 0) return fail("/settings/blending/transit_mm", "must be ≥ 0");
  if (b.weld_cnt < 0 || b.weld_cnt > 100) return fail("/settings/blending/weld_cnt", "must be in [0, 100]");
  if (b.transit_cnt < 0 || b.transit_cnt > 100) return fail("/settings/blending/transit_cnt", "must be in [0, 100]");
  if (s.process && (s.process->arc_schedule < 1 || s.process->arc_schedule > 99))
    return fail("/settings/process/arc_schedule", "must be in [1, 99]");
  if (s.tool_axes.x.axis == s.tool_axes.z.axis)
    return fail("/settings/tool_axes/z", "must be another method axis than tool_axes/x");
  if (s.fanuc.user_frame < 0 || s.fanuc.user_frame > 9) return fail("/settings/fanuc/user_frame", "must be in [0, 9]");
  if (s.fanuc.user_tool < 1 || s.fanuc.user_tool > 10) return fail("/settings/fanuc/user_tool", "must be in [1, 10]");
  return std::nullopt;
}

}  // namespace

std::optional<ExportError> validate(const ExportRequest& r) {
  const auto& points = r.control_points;
  if (points.empty()) return fail("/path", "needs at least one control point");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string at = "/path/" + std::to_string(k);
    if (auto e = check_pose(points[k].approach, at + "/approach")) return e;
    if (auto e = check_pose(points[k].weld, at + "/weld")) return e;
    if (auto e = check_pose(points[k].retreat, at + "/retreat")) return e;
  }
  // The targets in the order the robot visits them: approach 1, welds 1..N, retreat N.
  std::vector<std::pair<const geom::Pose*, std::string>> visited = {{&points[0].approach, "/path/0/approach"}};
  for (std::size_t k = 0; k < points.size(); ++k)
    visited.emplace_back(&points[k].weld, "/path/" + std::to_string(k) + "/weld");
  visited.emplace_back(&points.back().retreat, "/path/" + std::to_string(points.size() - 1) + "/retreat");
  for (std::size_t i = 1; i < visited.size(); ++i)
    if (same_target(*visited[i - 1].first, *visited[i].first))
      return fail(visited[i].second, "is the same target as the one before it (" + visited[i - 1].second + ")");

  if (r.settings.process && points.size() < 2)
    return fail("/path", "arc welding needs at least two weld points (arc start and arc end)");
  if (r.formats.empty()) return fail("/formats", "asks for no format");
  for (std::size_t i = 0; i < r.formats.size(); ++i)
    if (std::find(r.formats.begin(), r.formats.begin() + static_cast<long>(i), r.formats[i]) != r.formats.begin() + static_cast<long>(i))
      return fail("/formats/" + std::to_string(i), "is asked for twice");
  if (auto e = check_settings(r.settings)) return e;
  return check_names(r);
}

}  // namespace seampath::programs
