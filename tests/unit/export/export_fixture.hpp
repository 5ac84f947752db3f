#pragma once
// Inputs shared by the export tests: the three-point fillet seam of the golden files, and the
// round-trip helpers (the pose a program should hold, rotation distance with q ~ -q).
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "seampath/export/program.hpp"

namespace seampath::programs::testing {

// A fillet weld along +x at y = z = 0, the torch coming in at 45° from +z and -y: the method
// frame (DESIGN.md §3) has x along u = (0, 1, -1)/√2, y along the seam (+x), z = x × y.
inline Eigen::Matrix3d fillet_method_frame() {
  const double h = std::sqrt(0.5);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, h, -h);
  R.col(1) = Eigen::Vector3d(1, 0, 0);
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

inline geom::Pose pose_at(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  return {p, Eigen::Quaterniond(R)};
}

// Weld points at x = 100, 150, 200 mm; approach and retreat 50 mm back along u.
inline ExportRequest three_point_request() {
  ExportRequest r;
  const Eigen::Matrix3d R = fillet_method_frame();
  for (double x : {100.0, 150.0, 200.0}) {
    const Eigen::Vector3d weld(x, 0, 0);
    const Eigen::Vector3d out = weld - 50 * R.col(0);
    r.control_points.push_back({pose_at(out, R), pose_at(weld, R), pose_at(out, R)});
  }
  Settings& s = r.settings;
  s.program = "TeeFillet";
  s.module = "TeeFilletModule";
  s.tool.name = "tTorch";
  s.tool.tcp = {Eigen::Vector3d(0, 12.5, 380), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 9, Eigen::Vector3d::UnitY()))};
  s.tool.mass_kg = 2.5;
  s.tool.cog_mm = Eigen::Vector3d(0, 0, 150);
  s.work_object.name = "wobjTable";
  s.work_object.frame = {Eigen::Vector3d(800, -200, 650), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))};
  s.speeds = {150, 8, 200};
  s.process = Process{"seamTee", "weldTee", 2};
  r.formats = {Format::rapid, Format::krl, Format::ls, Format::xml, Format::json, Format::csv};
  return r;
}

// Angle of R_a^T R_b in radians (0 for the same rotation; q and -q give the same matrix).
inline double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace seampath::programs::testing
