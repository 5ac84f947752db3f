#include "seampath/export/euler.hpp"

#include <cmath>

namespace seampath::programs {

ZyxAngles zyx_from_rotation(const Eigen::Matrix3d& R) {
  ZyxAngles e;
  const double cos_b = std::hypot(R(0, 0), R(1, 0));
  e.b = std::atan2(-R(2, 0), cos_b);
  // Near b = ±90° the first column barely fixes a; any a is then as good as another, because c is
  // taken from the residual rotation below, which absorbs the error of a (its effect on the
  // result shrinks with cos b). Fixing a = 0 when the column is numerically vertical keeps the
  // output deterministic at the singularity.
  e.a = cos_b < 1e-12 ? 0.0 : std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d M = (Eigen::AngleAxisd(e.a, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(e.b, Eigen::Vector3d::UnitY())).toRotationMatrix().transpose() * R;
  e.c = std::atan2(M(2, 1), M(1, 1));  // M = Rx(c)
  return e;
}

Eigen::Matrix3d rotation_from_zyx(const ZyxAngles& e) {
  return (Eigen::AngleAxisd(e.a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(e.b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(e.c, Eigen::Vector3d::UnitX())).toRotationMatrix();
}

}  // namespace seampath::programs
