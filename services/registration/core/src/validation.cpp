// Input checks shared by the public functions, and the names of the enums.
#include <cmath>
#include <numbers>
#include <string>

#include "validation.hpp"

namespace seampath::registration {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::empty_input: return "empty_input";
    case ErrorCode::too_few_points: return "too_few_points";
    case ErrorCode::non_finite: return "non_finite";
    case ErrorCode::missing_normals: return "missing_normals";
    case ErrorCode::non_rigid_transform: return "non_rigid_transform";
    case ErrorCode::unit_mismatch: return "unit_mismatch";
    case ErrorCode::invalid_options: return "invalid_options";
    case ErrorCode::invalid_mesh: return "invalid_mesh";
  }
  return "unknown";
}

tl::expected<void, Error> validate_rigid(const Eigen::Isometry3d& T, const std::string& field) {
  if (!T.matrix().allFinite()) return tl::unexpected(Error{ErrorCode::non_finite, field, field + " is not finite"});
  const Eigen::Matrix3d R = T.linear();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const bool last_row = (T.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= 1e-12;
  if (orth > 1e-6 || std::abs(R.determinant() - 1) > 1e-6 || !last_row)
    return tl::unexpected(Error{ErrorCode::non_rigid_transform, field,
                                field + " is not a rigid transform (rotation not orthonormal within 1e-6, det " +
                                    std::to_string(R.determinant()) + ")"});
  return {};
}

std::array<double, 2> pose_difference(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  const Eigen::Isometry3d D = A.inverse() * B;
  const double angle = Eigen::AngleAxisd(D.linear()).angle() * 180.0 / std::numbers::pi;
  return {angle, (A.translation() - B.translation()).norm()};
}

namespace detail {

tl::expected<geom::Aabb, Error> validate_points(const std::vector<geom::Vec3>& pts, std::size_t min_points,
                                                const std::string& field) {
  if (pts.empty()) return tl::unexpected(Error{ErrorCode::empty_input, field, field + " is empty"});
  if (pts.size() < min_points)
    return tl::unexpected(Error{ErrorCode::too_few_points, field,
                                field + " has " + std::to_string(pts.size()) + " points, fewer than " +
                                    std::to_string(min_points)});
  geom::Aabb box;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite())
      return tl::unexpected(Error{ErrorCode::non_finite, field + "[" + std::to_string(i) + "]",
                                  "non-finite coordinate in " + field + "[" + std::to_string(i) + "]"});
    box.extend(pts[i]);
  }
  return box;
}

tl::expected<void, Error> validate_units(const geom::Aabb& cad, const geom::Aabb& scan, double limit) {
  const double a = cad.extent().norm(), b = scan.extent().norm();
  if (!(a > 0) || !(b > 0) || !(limit > 0)) return {};
  const double ratio = a / b;
  if (ratio >= limit || ratio <= 1 / limit)
    return tl::unexpected(Error{ErrorCode::unit_mismatch, "cad_sample",
                                "the CAD sample's extent is " + std::to_string(ratio) +
                                    " × the scan's: a likely unit error (metres vs millimetres?)"});
  return {};
}

}  // namespace detail
}  // namespace seampath::registration
