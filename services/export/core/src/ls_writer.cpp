// FANUC TP source (.LS): /PROG, /ATTR, /MN, /POS, /END. Positions X, Y, Z in mm and W, P, R in
// degrees with R = Rz(R)·Ry(P)·Rx(W); speeds in whole mm/sec; the user frame and tool numbers
// must hold the work object and the TCP on the controller.
#include <algorithm>
#include <cmath>
#include <vector>

#include "seampath/export/euler.hpp"
#include "names.hpp"
#include "text.hpp"
#include "writers.hpp"

namespace seampath::programs {
namespace {

std::string line(std::size_t n, const std::string& body) {
  std::string num = std::to_string(n);
  return std::string(num.size() < 4 ? 4 - num.size() : 0, ' ') + num + ":" + body + " ;\n";
}

long mm_per_sec(double v) { return std::max(1L, std::lround(v)); }

std::string termination(const Settings& s, ZoneKind z) {
  const int cnt = z == ZoneKind::transit ? s.blending.transit_cnt : z == ZoneKind::weld ? s.blending.weld_cnt : 0;
  return cnt > 0 ? "CNT" + std::to_string(cnt) : "FINE";
}

}  // namespace

std::string write_ls(const Plan& plan, const Settings& s) {
  std::vector<std::string> mn;
  std::size_t n = 0;
  mn.push_back(line(++n, "  UFRAME_NUM=" + std::to_string(s.fanuc.user_frame)));
  mn.push_back(line(++n, "  UTOOL_NUM=" + std::to_string(s.fanuc.user_tool)));
  const std::string arc = s.process ? "[" + std::to_string(s.process->arc_schedule) + "]" : "";
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    const std::string p = "P[" + std::to_string(i + 1) + "]";
    if (m.joint) {
      mn.push_back(line(++n, "J " + p + " " + std::to_string(s.joint_speed_percent) + "% " + termination(s, m.zone)));
    } else {
      mn.push_back(line(++n, "L " + p + " " + std::to_string(mm_per_sec(speed_of(s, m.speed))) + "mm/sec " +
                                 termination(s, m.zone)));
    }
    if (m.arc == ArcEvent::start) mn.push_back(line(++n, "  Arc Start" + arc));
    if (m.arc == ArcEvent::end) mn.push_back(line(++n, "  Arc End" + arc));
  }
  const std::string name = upper(s.program);
  std::string out = "/PROG  " + name + "\n/ATTR\nOWNER\t\t= MNEDITOR;\nCOMMENT\t\t= \"seampath\";\n";
  out += "FILE_NAME\t= ;\nVERSION\t\t= 0;\nLINE_COUNT\t= " + std::to_string(mn.size()) + ";\n";
  out += "PROTECT\t\t= READ_WRITE;\nTCD:  STACK_SIZE\t= 0,\n      TASK_PRIORITY\t= 50,\n      TIME_SLICE\t= 0,\n"
         "      BUSY_LAMP_OFF\t= 0,\n      ABORT_REQUEST\t= 0,\n      PAUSE_REQUEST\t= 0;\n";
  out += "DEFAULT_GROUP\t= 1,*,*,*,*;\nCONTROL_CODE\t= 00000000 00000000;\n/MN\n";
  for (const std::string& l : mn) out += l;
  out += "/POS\n";
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Target& t = plan.targets[plan.moves[i].target];
    const ZyxAngles e = zyx_from_rotation(t.rotation.toRotationMatrix());
    out += "P[" + std::to_string(i + 1) + "]{\n   GP1:\n\tUF : " + std::to_string(s.fanuc.user_frame) +
           ", UT : " + std::to_string(s.fanuc.user_tool) + ",\t\tCONFIG : 'N U T, 0, 0, 0',\n";
    out += "\tX = " + mm(t.position_mm.x()) + "  mm,\tY = " + mm(t.position_mm.y()) + "  mm,\tZ = " +
           mm(t.position_mm.z()) + "  mm,\n";
    out += "\tW = " + deg(e.c) + " deg,\tP = " + deg(e.b) + " deg,\tR = " + deg(e.a) + " deg\n};\n";
  }
  out += "/END\n";
  return out;
}

}  // namespace seampath::programs
