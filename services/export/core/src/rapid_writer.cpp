// ABB RAPID: CONST robtargets [[x,y,z],[q1,q2,q3,q4],[cf1,cf4,cf6,cfx],[9E9 × 6]] with
// q1..q4 = w,x,y,z, tooldata/wobjdata as PERS, speeds and zones as CONST data, one PROC.
#include "target_names.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

std::string target_name(const Target& t) { return rapid_target_name(t); }

const char* speed_name(SpeedKind k) {
  return k == SpeedKind::approach ? "vApproach" : k == SpeedKind::weld ? "vWeld" : "vRetreat";
}

// Predefined zones scale as zN = [FALSE, N, 1.5N, 1.5N, 0.15N, 1.5N, 0.15N] (z10 = [FALSE,10,15,15,1.5,15,1.5]).
std::string zonedata(double r) {
  return "[FALSE," + mm(r) + "," + mm(1.5 * r) + "," + mm(1.5 * r) + "," + mm(0.15 * r) + "," + mm(1.5 * r) + "," +
         mm(0.15 * r) + "]";
}

std::string zone_name(const Settings& s, ZoneKind z) {
  if (z == ZoneKind::transit && s.blending.transit_mm > 0) return "zTransit";
  if (z == ZoneKind::weld && s.blending.weld_mm > 0) return "zWeld";
  return "fine";
}

std::string pose_data(const geom::Pose& p) { return "[[" + mm_list(p.position) + "],[" + quat_list(geom::canonical_sign(p.rotation)) + "]]"; }

}  // namespace

std::string write_rapid(const Plan& plan, const Settings& s) {
  std::string out = "MODULE " + s.module + "\n";
  out += "  ! seampath export: " + std::to_string(plan.moves.size() - 2) +
         " weld points; targets are the TCP in " + s.work_object.name + ", tool z = method " +
         axis_name(s.tool_axes.z) + ", tool x = method " + axis_name(s.tool_axes.x) + "\n";
  const ToolData& t = s.tool;
  out += "  PERS tooldata " + t.name + " := [TRUE," + pose_data(t.tcp) + ",[" + fixed(t.mass_kg, 4) + ",[" +
         mm_list(t.cog_mm) + "],[1,0,0,0],0,0,0]];\n";
  out += "  PERS wobjdata " + s.work_object.name + " := [FALSE,TRUE,\"\"," + pose_data(s.work_object.frame) +
         ",[[0,0,0],[1,0,0,0]]];\n";
  for (SpeedKind k : {SpeedKind::approach, SpeedKind::weld, SpeedKind::retreat})  // [v_tcp, v_ori, v_leax, v_reax] as v100
    out += std::string("  CONST speeddata ") + speed_name(k) + " := [" + mm(speed_of(s, k)) + ",500,5000,1000];\n";
  if (s.blending.transit_mm > 0) out += "  CONST zonedata zTransit := " + zonedata(s.blending.transit_mm) + ";\n";
  if (s.blending.weld_mm > 0 && plan.moves.size() > 4) out += "  CONST zonedata zWeld := " + zonedata(s.blending.weld_mm) + ";\n";
  for (std::size_t i : plan.moved_targets()) {
    const Target& tg = plan.targets[i];
    out += "  CONST robtarget " + target_name(tg) + " := [[" + mm_list(tg.position_mm) + "],[" + quat_list(tg.rotation) +
           "],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]];\n";
  }
  out += "\n  PROC " + s.program + "()\n";
  out += "    ! offline targets carry no arm configuration: let the controller choose it\n";
  out += "    ConfJ \\Off;\n    ConfL \\Off;\n";
  const std::string tail = ", " + t.name + " \\WObj:=" + s.work_object.name + ";\n";
  for (const Move& m : plan.moves) {
    const std::string target = target_name(plan.targets[m.target]);
    const std::string speed = speed_name(m.speed), zone = zone_name(s, m.zone);
    if (m.arc != ArcEvent::none) {
      const char* instr = m.arc == ArcEvent::start ? "ArcLStart " : m.arc == ArcEvent::end ? "ArcLEnd " : "ArcL ";
      out += "    " + std::string(instr) + target + ", " + speed + ", " + s.process->seam_data + ", " +
             s.process->weld_data + ", " + zone + tail;
    } else {
      out += std::string("    ") + (m.joint ? "MoveJ " : "MoveL ") + target + ", " + speed + ", " + zone + tail;
    }
  }
  out += "  ENDPROC\nENDMODULE\n";
  return out;
}

}  // namespace seampath::programs
