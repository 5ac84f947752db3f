// A translated control point's uncertainty from the scan's noise (issue 15: say when the scan
// cannot place the weld to the accuracy asked, rather than proceed on a guess).
#include "point_uncertainty.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace seampath::registration::detail {

using geom::Vec3;

Eigen::Matrix3d point_covariance(const TranslatedControlPoint& cp, const Conditioning& cond) {
  // The pose's covariance in the conditioning's coordinates x = [L·a; t] (a: rotation vector,
  // t: motion of the centre), and its effect at the point: dX = a × (X − c) + t.
  // Along each direction: the error the scan's noise leaves, and how far the final pass's own
  // pairs would still move the pose (Conditioning::unsettled_mm: the iterations' pairs that
  // the final pass does not count held it there, a bias the noise does not show).
  Eigen::Matrix<double, 6, 6> pose = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < 6; ++k) {
    const double e = std::hypot(cond.expected_error_mm(k), cond.unsettled_mm(k));
    const bool weak = std::any_of(cond.weak.begin(), cond.weak.end(), [&](const WeakDirection& w) { return w.index == k; });
    if (weak || !std::isfinite(e)) continue;
    pose += e * e * cond.eigenvectors.col(k) * cond.eigenvectors.col(k).transpose();
  }
  const double L = std::max(cond.length_scale_mm, 1e-9);
  const Vec3 r = cp.registered - cond.centre;
  Eigen::Matrix<double, 3, 6> J;
  Eigen::Matrix3d rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  J << -rx / L, Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d line = J * pose * J.transpose();  // of the registered point, hence of its line
  // What of the line's motion reaches the measured point. A seam's point: none across the seam
  // (the corner line is measured; the line only slides the point along it, along the seam).
  // A seam on one face where the registered CAD has it: that face moves with the pose.
  if (cp.on_seam && cp.registered_normal.squaredNorm() > 0.25) {
    const double var = cp.registered_normal.dot(line * cp.registered_normal);
    return cp.covariance + var * cp.registered_gain * cp.registered_gain.transpose();
  }
  if (cp.on_seam) return cp.covariance;
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  if (cp.surface_normal.squaredNorm() > 0.25) {
    // A plane's crossing: the moved line meets the measured plane at (I − u nᵀ/(n·u)) δ.
    const Vec3 n = cp.surface_normal.normalized();
    const double c = n.dot(cp.u);
    if (std::abs(c) > 1e-3) M -= cp.u * n.transpose() / c;
  }
  return cp.covariance + M * line * M.transpose();
}

double across_seam_sigma(const Eigen::Matrix3d& covariance, const Vec3& tangent) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  if (tangent.norm() > 1e-9) P -= tangent.normalized() * tangent.normalized().transpose();
  const Eigen::Matrix3d across = P * covariance * P;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (across + across.transpose()), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues()(2), 0.0));
}

}  // namespace seampath::registration::detail
