// DESIGN.md §3 / paper §3: tool frames along the picked control points and the paper's angles.
#include "seampath/path/tool_frames.hpp"

#include <cmath>
#include <numbers>

namespace seampath::path {

namespace {

// Positions are in mm: a vector shorter than a picometre is a repeated point, not a direction.
constexpr double kZeroLengthMm = 1e-9;
// y = q without its x component; a remainder below this fraction of |q| has no usable direction.
constexpr double kParallelFraction = 1e-9;
// cos φ below this is the gimbal case φ = ±π/2 (θ and β are then not separable; see below).
constexpr double kGimbalCos = 1e-12;

Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, geom::Vec3::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, geom::Vec3::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, geom::Vec3::UnitZ()).toRotationMatrix(); }

ToolFrame make_frame(const geom::Vec3& x, const geom::Vec3& y) {
  ToolFrame f;
  f.rotation.col(0) = x;
  f.rotation.col(1) = y;
  f.rotation.col(2) = x.cross(y);
  f.quaternion = geom::canonical_sign(Eigen::Quaterniond(f.rotation).normalized());
  f.angles = angles_from_rotation(f.rotation);
  return f;
}

// One point has no q: the base axis least aligned with x gives the best-conditioned y.
geom::Vec3 fallback_q(const geom::Vec3& x) {
  Eigen::Index axis = 0;
  x.cwiseAbs().minCoeff(&axis);
  return geom::Vec3::Unit(axis);
}

PathError error(PathErrorCode code, std::size_t index, const char* what) {
  return PathError{code, index, "control point " + std::to_string(index) + ": " + what};
}

}  // namespace

Eigen::Matrix3d rotation_from_angles(const PaperAngles& a) {
  return rot_y(-a.theta) * rot_z(a.phi) * rot_x(a.beta);
}

// Multiplying out R = Ry(−θ)·Rz(φ)·Rx(β) (c = cos, s = sin):
//   R = | cθcφ   −cθsφcβ − sθsβ   cθsφsβ − sθcβ |
//       | sφ      cφcβ            −cφsβ         |
//       | sθcφ   −sθsφcβ + cθsβ   sθsφsβ + cθcβ |
// so sin φ = R(1,0), θ = atan2(R(2,0), R(0,0)) and β = atan2(−R(1,2), R(1,1)) while cos φ > 0.
// φ = atan2(R(1,0), hypot(R(0,0), R(2,0))) is the same angle, better conditioned near ±π/2 than asin.
// For β we use Rx(β) = Rz(φ)ᵀ·Ry(−θ)ᵀ·R (entries (2,1) = sβ, (1,1) = cβ) instead of the first
// row formula: it absorbs the rounding in θ, so the round trip stays exact when cos φ is small.
// Gimbal (cos φ ≈ 0, sin φ = s = ±1): column 0 vanishes and R(0,2) = −sin(θ − sβ),
// R(2,2) = cos(θ − sβ); only θ − sβ is defined, so β = 0 and θ = atan2(−R(0,2), R(2,2)).
PaperAngles angles_from_rotation(const Eigen::Matrix3d& R) {
  PaperAngles a;
  const double c_phi = std::hypot(R(0, 0), R(2, 0));
  if (c_phi < kGimbalCos) {
    a.phi = std::copysign(std::numbers::pi / 2, R(1, 0));
    a.theta = std::atan2(-R(0, 2), R(2, 2));
    a.beta = 0;
    return a;
  }
  a.phi = std::atan2(R(1, 0), c_phi);
  a.theta = std::atan2(R(2, 0), R(0, 0));
  const Eigen::Matrix3d Rx = rot_z(a.phi).transpose() * rot_y(-a.theta).transpose() * R;
  a.beta = std::atan2(Rx(2, 1), Rx(1, 1));
  return a;
}

// Checks run point by point in order; for point k: u (zero_approach at k), then q
// (duplicate_p1 at k + 1, the second of the two equal p1), then q ∥ u (at k).
tl::expected<std::vector<ControlPointFrames>, PathError> build_path(std::span<const ControlPointInput> points,
                                                                    const PathOptions& options) {
  if (points.empty()) return tl::unexpected(error(PathErrorCode::no_points, 0, "no control points"));
  const std::size_t n = points.size();
  std::vector<ControlPointFrames> path;
  path.reserve(n);
  geom::Vec3 q = geom::Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& [p1, p2] = points[k];
    ControlPointFrames cp;
    cp.u = p2 - p1;
    const double u_len = cp.u.norm();
    if (!(u_len > kZeroLengthMm))  // also rejects NaN
      return tl::unexpected(error(PathErrorCode::zero_approach, k, "p2 equals p1 (u = 0)"));
    const geom::Vec3 x = cp.u / u_len;

    if (k + 1 < n) {
      q = points[k + 1].p1 - p1;
      if (!(q.norm() > kZeroLengthMm))
        return tl::unexpected(error(PathErrorCode::duplicate_p1, k + 1, "p1 repeats the previous point's p1 (q = 0)"));
    } else if (n == 1) {
      q = fallback_q(x);
    }  // else: the last point keeps the previous q
    cp.q = q;

    const geom::Vec3 y_raw = q - q.dot(x) * x;
    const double y_len = y_raw.norm();
    if (!(y_len >= kParallelFraction * q.norm()) || y_len == 0)
      return tl::unexpected(error(PathErrorCode::q_parallel_to_u, k, "q is parallel to u: y is undefined"));
    cp.frame = make_frame(x, y_raw / y_len);

    cp.weld = p2;
    cp.approach = options.approach == ApproachMode::offset ? geom::Vec3(p2 - options.offset_mm * x) : p1;
    cp.retreat = cp.approach;
    path.push_back(cp);
  }
  return path;
}

}  // namespace seampath::path
