// The path as XML for RobotStudio import (paper §6: control and approach points to an XML file),
// valid against proto-json/export-program.xsd. Every pose of the path is a Target; Moves is the
// sequence the robot programs run.
#include "target_names.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

std::string attr(const std::string& name, const std::string& value) { return " " + name + "=\"" + value + "\""; }

// Names are identifiers (validated), so no attribute value needs escaping.
std::string pose_attrs(const geom::Vec3& p, const Eigen::Quaterniond& q) {
  return attr("x", mm(p.x())) + attr("y", mm(p.y())) + attr("z", mm(p.z())) + attr("q1", fixed(q.w(), kQuatDecimals)) +
         attr("q2", fixed(q.x(), kQuatDecimals)) + attr("q3", fixed(q.y(), kQuatDecimals)) +
         attr("q4", fixed(q.z(), kQuatDecimals));
}

}  // namespace

std::string write_xml(const Plan& plan, const Settings& s) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<SeampathProgram" + attr("version", "1") + attr("name", s.program) + attr("module", s.module) +
         attr("units", "mm") + attr("quaternionOrder", "w x y z") + ">\n";
  out += "  <Tool" + attr("name", s.tool.name) + attr("massKg", fixed(s.tool.mass_kg, 4)) + ">\n";
  out += "    <Tcp" + pose_attrs(s.tool.tcp.position, geom::canonical_sign(s.tool.tcp.rotation)) + "/>\n";
  out += "    <CentreOfGravity" + attr("x", mm(s.tool.cog_mm.x())) + attr("y", mm(s.tool.cog_mm.y())) +
         attr("z", mm(s.tool.cog_mm.z())) + "/>\n  </Tool>\n";
  out += "  <WorkObject" + attr("name", s.work_object.name) + ">\n    <Frame" +
         pose_attrs(s.work_object.frame.position, geom::canonical_sign(s.work_object.frame.rotation)) +
         "/>\n  </WorkObject>\n";
  out += "  <ToolAxes" + attr("x", axis_name(s.tool_axes.x)) + attr("z", axis_name(s.tool_axes.z)) + "/>\n";
  out += "  <Speeds" + attr("approach", mm(s.speeds.approach)) + attr("weld", mm(s.speeds.weld)) +
         attr("retreat", mm(s.speeds.retreat)) + "/>\n";
  out += "  <Targets>\n";
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const Target& t = plan.targets[i];
    out += "    <Target" + attr("order", std::to_string(i + 1)) + attr("name", rapid_target_name(t)) +
           attr("role", role_name(t.role)) + attr("controlPoint", std::to_string(t.control_point + 1)) +
           pose_attrs(t.position_mm, t.rotation) + "/>\n";
  }
  out += "  </Targets>\n  <Moves>\n";
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    out += "    <Move" + attr("order", std::to_string(i + 1)) + attr("target", rapid_target_name(plan.targets[m.target])) +
           attr("type", m.joint ? "joint" : "linear") + attr("speed", speed_kind_name(m.speed)) +
           attr("zone", zone_kind_name(m.zone)) + attr("arc", arc_name(m.arc)) + "/>\n";
  }
  out += "  </Moves>\n</SeampathProgram>\n";
  return out;
}

}  // namespace seampath::programs
