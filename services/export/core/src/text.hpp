#pragma once
// Fixed-precision numbers for the program files. Precision that survives the round trip of
// issue 6 (1e-3 mm, 1e-6 rad): mm with 4 decimals (±5e-5 mm), quaternion components with 8
// (≤ 2e-8 rad), angles in degrees with 6 (each ±5e-7° = 9e-9 rad, three of them ≤ 3e-8 rad).
#include <string>

#include <Eigen/Geometry>

#include "plan.hpp"

namespace seampath::programs {

inline constexpr int kMmDecimals = 4;
inline constexpr int kQuatDecimals = 8;
inline constexpr int kDegDecimals = 6;

// printf("%.*f"), with "-0.000" written as "0.000" (rounding must not invent a sign).
[[nodiscard]] std::string fixed(double v, int decimals);
[[nodiscard]] inline std::string mm(double v) { return fixed(v, kMmDecimals); }
[[nodiscard]] inline std::string deg(double rad) { return fixed(rad * 180.0 / 3.14159265358979323846, kDegDecimals); }

// "x,y,z" in mm and "w,x,y,z" (RAPID q1..q4), comma-separated without spaces.
[[nodiscard]] std::string mm_list(const Eigen::Vector3d& p);
[[nodiscard]] std::string quat_list(const Eigen::Quaterniond& q);

[[nodiscard]] double speed_of(const Settings& s, SpeedKind k);  // mm/s
[[nodiscard]] std::string role_name(Role r);

}  // namespace seampath::programs
