#include "text.hpp"

#include <cstdio>

namespace seampath::programs {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string mm_list(const Eigen::Vector3d& p) { return mm(p.x()) + "," + mm(p.y()) + "," + mm(p.z()); }

std::string quat_list(const Eigen::Quaterniond& q) {
  return fixed(q.w(), kQuatDecimals) + "," + fixed(q.x(), kQuatDecimals) + "," + fixed(q.y(), kQuatDecimals) +
         "," + fixed(q.z(), kQuatDecimals);
}

double speed_of(const Settings& s, SpeedKind k) {
  switch (k) {
    case SpeedKind::approach: return s.speeds.approach;
    case SpeedKind::weld: return s.speeds.weld;
    case SpeedKind::retreat: return s.speeds.retreat;
  }
  return s.speeds.approach;
}

std::string role_name(Role r) {
  return r == Role::approach ? "approach" : r == Role::weld ? "weld" : "retreat";
}

}  // namespace seampath::programs
