#pragma once
// Z-Y-X Euler angles as KUKA (A, B, C) and FANUC (R, P, W) write orientations:
// R = Rz(a)·Ry(b)·Rx(c), angles in radians here, degrees in the files.
#include <Eigen/Geometry>

namespace seampath::programs {

struct ZyxAngles {
  double a = 0;  // about z (KUKA A, FANUC R)
  double b = 0;  // about y (KUKA B, FANUC P), in [-π/2, π/2]
  double c = 0;  // about x (KUKA C, FANUC W)
};

// Exact for every rotation, including the singularity b = ±π/2, where a and c are not unique:
// there a = 0 and c takes the whole rotation about x.
[[nodiscard]] ZyxAngles zyx_from_rotation(const Eigen::Matrix3d& R);
[[nodiscard]] Eigen::Matrix3d rotation_from_zyx(const ZyxAngles& e);

}  // namespace seampath::programs
