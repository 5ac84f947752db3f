#pragma once
// Small readers of the generated files, written for the tests from the formats' syntax (not from
// the writers): they pull the poses back out so that the round trip can be checked.
#include <regex>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace seampath::programs::testing {

struct ReadPose {
  std::string name;
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
};

inline double num(const std::ssub_match& m) { return std::stod(m.str()); }
inline constexpr double kDeg = M_PI / 180.0;

// Rz(a)·Ry(b)·Rx(c), angles in degrees: KRL A, B, C and FANUC R, P, W.
inline Eigen::Matrix3d zyx_deg(double a, double b, double c) {
  return (Eigen::AngleAxisd(a * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c * kDeg, Eigen::Vector3d::UnitX())).toRotationMatrix();
}

// [w, x, y, z] → rotation, normalising what 8 printed decimals left.
inline Eigen::Matrix3d quat(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

#define SP_NUM "(-?[0-9]+(?:\\.[0-9]+)?)"

// RAPID: CONST robtarget name := [[x,y,z],[q1,q2,q3,q4],[cf…],[9E9…]];
inline std::vector<ReadPose> read_rapid_robtargets(const std::string& text) {
  static const std::regex re("CONST robtarget (\\w+) := \\[\\[" SP_NUM "," SP_NUM "," SP_NUM "\\],\\[" SP_NUM "," SP_NUM
                             "," SP_NUM "," SP_NUM "\\],\\[[-0-9,]+\\],\\[9E9,9E9,9E9,9E9,9E9,9E9\\]\\];");
  std::vector<ReadPose> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    const auto& m = *it;
    out.push_back({m[1], {num(m[2]), num(m[3]), num(m[4])}, quat(num(m[5]), num(m[6]), num(m[7]), num(m[8]))});
  }
  return out;
}

// RAPID PROC: the robtarget each move instruction goes to, in order.
inline std::vector<std::string> read_rapid_moves(const std::string& text) {
  static const std::regex re("\\n    (?:MoveJ|MoveL|ArcLStart|ArcL|ArcLEnd) (\\w+),");
  std::vector<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) out.push_back((*it)[1]);
  return out;
}

// KRL .dat: DECL E6POS name={X x,Y y,Z z,A a,B b,C c,…}
inline std::vector<ReadPose> read_krl_e6pos(const std::string& text) {
  static const std::regex re("DECL E6POS (\\w+)=\\{X " SP_NUM ",Y " SP_NUM ",Z " SP_NUM ",A " SP_NUM ",B " SP_NUM
                             ",C " SP_NUM "[,}]");
  std::vector<ReadPose> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    const auto& m = *it;
    out.push_back({m[1], {num(m[2]), num(m[3]), num(m[4])}, zyx_deg(num(m[5]), num(m[6]), num(m[7]))});
  }
  return out;
}

// KRL .src: the target of each PTP / LIN, in order.
inline std::vector<std::string> read_krl_moves(const std::string& text) {
  static const std::regex re("\\n  (?:PTP|LIN) (\\w+)");
  std::vector<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) out.push_back((*it)[1]);
  return out;
}

// FANUC /POS: P[n]{ GP1: … X = x mm, Y = y mm, Z = z mm, W = w deg, P = p deg, R = r deg };
inline std::vector<ReadPose> read_ls_positions(const std::string& text) {
  static const std::regex re("P\\[([0-9]+)\\]\\{\\s*GP1:[^X]*X = " SP_NUM "\\s+mm,\\s*Y = " SP_NUM "\\s+mm,\\s*Z = " SP_NUM
                             "\\s+mm,\\s*W = " SP_NUM "\\s+deg,\\s*P = " SP_NUM "\\s+deg,\\s*R = " SP_NUM "\\s+deg\\s*\\};");
  std::vector<ReadPose> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    const auto& m = *it;
    out.push_back({"P[" + m[1].str() + "]", {num(m[2]), num(m[3]), num(m[4])}, zyx_deg(num(m[7]), num(m[6]), num(m[5]))});
  }
  return out;
}

// FANUC /MN: the position register of each J / L line, in order.
inline std::vector<std::string> read_ls_moves(const std::string& text) {
  static const std::regex re("\\n *[0-9]+:[JL] (P\\[[0-9]+\\])");
  std::vector<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) out.push_back((*it)[1]);
  return out;
}

// XML and CSV targets: name, x, y, z, q1..q4 (every pose of the path, in order).
inline std::vector<ReadPose> read_xml_targets(const std::string& text) {
  static const std::regex re("<Target order=\"[0-9]+\" name=\"(\\w+)\" role=\"\\w+\" controlPoint=\"[0-9]+\" x=\"" SP_NUM
                             "\" y=\"" SP_NUM "\" z=\"" SP_NUM "\" q1=\"" SP_NUM "\" q2=\"" SP_NUM "\" q3=\"" SP_NUM
                             "\" q4=\"" SP_NUM "\"/>");
  std::vector<ReadPose> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    const auto& m = *it;
    out.push_back({m[1], {num(m[2]), num(m[3]), num(m[4])}, quat(num(m[5]), num(m[6]), num(m[7]), num(m[8]))});
  }
  return out;
}

inline std::vector<ReadPose> read_csv_targets(const std::string& text) {
  static const std::regex re("\\n[0-9]+,(\\w+),\\w+,[0-9]+,[0-9]+," SP_NUM "," SP_NUM "," SP_NUM "," SP_NUM "," SP_NUM
                             "," SP_NUM "," SP_NUM "(?=\\n)");
  std::vector<ReadPose> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    const auto& m = *it;
    out.push_back({m[1], {num(m[2]), num(m[3]), num(m[4])}, quat(num(m[5]), num(m[6]), num(m[7]), num(m[8]))});
  }
  return out;
}

#undef SP_NUM

}  // namespace seampath::programs::testing
