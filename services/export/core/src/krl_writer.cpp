// KUKA KRL: E6POS targets and FRAMEs in the .dat, motion in the .src. Orientation as A, B, C in
// degrees with R = Rz(A)·Ry(B)·Rx(C); $VEL.CP in m/s (the input is mm/s).
#include "seampath/export/euler.hpp"
#include "names.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

std::string target_name(const Target& t) { return "X" + upper(t.label()); }  // XAPPROACH1, XWELD2

std::string abc(const Eigen::Matrix3d& R) {
  const ZyxAngles e = zyx_from_rotation(R);
  return "A " + deg(e.a) + ",B " + deg(e.b) + ",C " + deg(e.c);
}

std::string frame(const geom::Vec3& p, const Eigen::Matrix3d& R) {
  return "{X " + mm(p.x()) + ",Y " + mm(p.y()) + ",Z " + mm(p.z()) + "," + abc(R) + "}";
}

std::string header() { return "&ACCESS RVP\n&REL 1\n"; }

}  // namespace

std::string write_krl_dat(const Plan& plan, const Settings& s) {
  std::string out = header() + "DEFDAT " + s.program + "\n";
  out += "; TCP and base of the program, set in " + s.program + ".src\n";
  out += "DECL FRAME " + s.tool.name + "=" + frame(s.tool.tcp.position, s.tool.tcp.rotation.normalized().toRotationMatrix()) + "\n";
  out += "DECL FRAME " + s.work_object.name + "=" +
         frame(s.work_object.frame.position, s.work_object.frame.rotation.normalized().toRotationMatrix()) + "\n";
  out += "; targets: the TCP in " + s.work_object.name + "; S and T are left to the controller\n";
  for (std::size_t i : plan.moved_targets()) {
    const Target& t = plan.targets[i];
    const Eigen::Matrix3d R = t.rotation.toRotationMatrix();
    out += "DECL E6POS " + target_name(t) + "={X " + mm(t.position_mm.x()) + ",Y " + mm(t.position_mm.y()) + ",Z " +
           mm(t.position_mm.z()) + "," + abc(R) + ",E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0}\n";
  }
  out += "ENDDAT\n";
  return out;
}

std::string write_krl_src(const Plan& plan, const Settings& s) {
  std::string out = header() + "DEF " + s.program + "()\n";
  out += "  ; seampath export: tool z = method " + axis_name(s.tool_axes.z) + ", tool x = method " +
         axis_name(s.tool_axes.x) + "\n";
  out += "  BAS(#INITMOV,0)\n";
  out += "  BAS(#VEL_PTP," + std::to_string(s.joint_speed_percent) + ")\n";
  out += "  $TOOL=" + s.tool.name + "\n";
  out += "  $LOAD.M=" + fixed(s.tool.mass_kg, 4) + "\n";
  out += "  $LOAD.CM={X " + mm(s.tool.cog_mm.x()) + ",Y " + mm(s.tool.cog_mm.y()) + ",Z " + mm(s.tool.cog_mm.z()) +
         ",A 0.0,B 0.0,C 0.0}\n";
  out += "  $BASE=" + s.work_object.name + "\n";
  double vel = -1, cdis = -1;
  for (const Move& m : plan.moves) {
    const Target& t = plan.targets[m.target];
    const double blend = m.zone == ZoneKind::transit ? s.blending.transit_mm : m.zone == ZoneKind::weld ? s.blending.weld_mm : 0;
    if (blend > 0 && blend != cdis) {
      out += "  $APO.CDIS=" + mm(blend) + "\n";
      cdis = blend;
    }
    if (!m.joint && speed_of(s, m.speed) != vel) {
      vel = speed_of(s, m.speed);
      out += "  $VEL.CP=" + fixed(vel / 1000.0, 6) + "\n";  // m/s
    }
    out += std::string("  ") + (m.joint ? "PTP " : "LIN ") + target_name(t) + (blend > 0 ? " C_DIS" : "") + "\n";
    // ArcTech inline forms depend on the controller's technology package; mark where they go.
    if (m.arc == ArcEvent::start)
      out += "  ; ARC ON here: seam " + s.process->seam_data + ", weld " + s.process->weld_data + "\n";
    if (m.arc == ArcEvent::end) out += "  ; ARC OFF here\n";
  }
  out += "END\n";
  return out;
}

}  // namespace seampath::programs
