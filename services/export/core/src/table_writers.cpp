// JSON and CSV: every pose of the path (not only the ones the programs visit), for other tools.
// Written by hand with the same fixed precision as the robot files, so that the text is
// byte-stable (golden files) and numbers agree across formats.
#include "target_names.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }  // identifiers need no escaping

std::string pose_json(const geom::Vec3& p, const Eigen::Quaterniond& r) {
  return "{\"position\": [" + mm(p.x()) + ", " + mm(p.y()) + ", " + mm(p.z()) + "], \"quaternion\": [" +
         fixed(r.w(), kQuatDecimals) + ", " + fixed(r.x(), kQuatDecimals) + ", " + fixed(r.y(), kQuatDecimals) + ", " +
         fixed(r.z(), kQuatDecimals) + "]}";
}

}  // namespace

std::string write_json(const Plan& plan, const Settings& s) {
  const auto moved = move_numbers(plan);
  std::string out = "{\n  \"format\": \"seampath-program\",\n  \"version\": 1,\n";
  out += "  \"program\": " + q(s.program) + ",\n  \"units\": \"mm\",\n";
  out += "  \"tool\": {\"name\": " + q(s.tool.name) + ", \"tcp\": " +
         pose_json(s.tool.tcp.position, geom::canonical_sign(s.tool.tcp.rotation)) + ", \"mass_kg\": " +
         fixed(s.tool.mass_kg, 4) + ", \"cog_mm\": [" + mm(s.tool.cog_mm.x()) + ", " + mm(s.tool.cog_mm.y()) + ", " +
         mm(s.tool.cog_mm.z()) + "]},\n";
  out += "  \"work_object\": {\"name\": " + q(s.work_object.name) + ", \"frame\": " +
         pose_json(s.work_object.frame.position, geom::canonical_sign(s.work_object.frame.rotation)) + "},\n";
  out += "  \"tool_axes\": {\"x\": " + q(axis_name(s.tool_axes.x)) + ", \"z\": " + q(axis_name(s.tool_axes.z)) + "},\n";
  out += "  \"targets\": [\n";
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const Target& t = plan.targets[i];
    const std::string pose = pose_json(t.position_mm, t.rotation);
    out += "    {\"order\": " + std::to_string(i + 1) + ", \"name\": " + q(rapid_target_name(t)) + ", \"role\": " +
           q(role_name(t.role)) + ", \"control_point\": " + std::to_string(t.control_point + 1) + ", \"move\": " +
           std::to_string(moved[i]) + ", " + pose.substr(1, pose.size() - 2) + "}" +
           (i + 1 < plan.targets.size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"moves\": [\n";
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    out += "    {\"target\": " + q(rapid_target_name(plan.targets[m.target])) + ", \"type\": " +
           q(m.joint ? "joint" : "linear") + ", \"speed_mm_s\": " + mm(speed_of(s, m.speed)) + ", \"zone\": " +
           q(zone_kind_name(m.zone)) + ", \"arc\": " + q(arc_name(m.arc)) + "}" + (i + 1 < plan.moves.size() ? ",\n" : "\n");
  }
  out += "  ]\n}\n";
  return out;
}

std::string write_csv(const Plan& plan, const Settings&) {
  const auto moved = move_numbers(plan);
  std::string out = "order,name,role,control_point,move,x_mm,y_mm,z_mm,qw,qx,qy,qz\n";
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const Target& t = plan.targets[i];
    out += std::to_string(i + 1) + "," + rapid_target_name(t) + "," + role_name(t.role) + "," +
           std::to_string(t.control_point + 1) + "," + std::to_string(moved[i]) + "," + mm_list(t.position_mm) + "," +
           quat_list(t.rotation) + "\n";
  }
  return out;
}

}  // namespace seampath::programs
