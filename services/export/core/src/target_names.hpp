#pragma once
// The name a target has in the RAPID module, reused by the XML, JSON and CSV files so that a
// RobotStudio import and the module name the same target alike.
#include <cctype>
#include <string>

#include "plan.hpp"

namespace seampath::programs {

inline std::string rapid_target_name(const Target& t) {
  std::string label = t.label();
  label[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(label[0])));
  return "p" + label;  // pApproach1, pWeld2, pRetreat3
}

// Position of each target in the motion sequence (1-based), 0 for targets the program skips.
inline std::vector<std::size_t> move_numbers(const Plan& plan) {
  std::vector<std::size_t> out(plan.targets.size(), 0);
  for (std::size_t i = 0; i < plan.moves.size(); ++i) out[plan.moves[i].target] = i + 1;
  return out;
}

inline const char* speed_kind_name(SpeedKind k) {
  return k == SpeedKind::approach ? "approach" : k == SpeedKind::weld ? "weld" : "retreat";
}
inline const char* zone_kind_name(ZoneKind z) { return z == ZoneKind::fine ? "fine" : z == ZoneKind::transit ? "transit" : "weld"; }
inline const char* arc_name(ArcEvent a) {
  return a == ArcEvent::none ? "none" : a == ArcEvent::start ? "start" : a == ArcEvent::on ? "on" : "end";
}

}  // namespace seampath::programs
