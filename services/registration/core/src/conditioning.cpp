// How well the scan constrains the pose (issue 5: say so rather than report a false precision;
// issue 15: judge it in absolute terms). The point-to-plane normal matrix Σ w·J·Jᵀ,
// J = [(p − c)×n / L; n], has one eigenvalue per direction of motion; L (the RMS radius of the
// pairs about c) turns rotations into millimetres of motion at the sample's scale. n is the CAD
// sample's normal where it has one: the part's geometry, not the scan's noisy normals, says which
// motions change the distances (two flat plates at a straight seam give exactly nothing along
// it; a small block's face gives what its pairs give). A direction's expected error is
// σ / √(Σw · λ), σ the pairs' RMS distance (at least kNoiseFloorMm): a small feature that
// fixes a direction counts, however small next to the strongest direction.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>

#include "icp_internal.hpp"

namespace seampath::registration::detail {

namespace {
constexpr double kNoiseFloorMm = 0.02;  // exact synthetic data must not look infinitely precise
constexpr double kMinSupport = 20;      // pairs a direction needs behind it to count as fixed
// The pairs that agree in normal, at the pose found, would move it this far along a direction
// (and 3 × its expected error): the pose has not settled there. The iterations count every pair
// (see IcpOptions::max_normal_angle_deg), and pairs of a CAD face with the wrong scan surface can
// hold the pose millimetres short along a direction that few right pairs fix (a block's face).
constexpr double kUnsettledMm = 0.1;

std::string vec_text(const geom::Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f, %.3f]", v.x(), v.y(), v.z());
  return buf;
}
}  // namespace

Conditioning conditioning_of(const Correspondences& c, const WeakThresholds& weak) {
  Conditioning out;
  geom::Vec3 centre = geom::Vec3::Zero();
  double wsum = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i)
    if (c.w[i] > 0) centre += c.w[i] * c.p[i], wsum += c.w[i];
  if (!(wsum > 0)) return out;
  centre /= wsum;
  double r2 = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i)
    if (c.w[i] > 0) r2 += c.w[i] * (c.p[i] - centre).squaredNorm();
  const double L = std::max(std::sqrt(r2 / wsum), 1e-9);
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    if (!(c.w[i] > 0)) continue;
    const geom::Vec3& n = c.np[i].squaredNorm() > 0.25 ? c.np[i] : c.nq[i];
    Eigen::Matrix<double, 6, 1> J;
    J << (c.p[i] - centre).cross(n) / L, n;
    A.selfadjointView<Eigen::Upper>().rankUpdate(J, c.w[i]);
  }
  A = A.selfadjointView<Eigen::Upper>();
  A /= wsum;  // per pair, so the figures do not grow with the sample size
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A);
  out.eigenvalues = eig.eigenvalues();
  out.eigenvectors = eig.eigenvectors();
  out.length_scale_mm = L;
  out.centre = centre;
  const double top = out.eigenvalues(5);
  out.ratio = top > 0 ? std::max(out.eigenvalues(0), 0.0) / top : 0;
  double d2 = 0, dw = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i)
    if (c.w[i] > 0) d2 += c.w[i] * c.d[i] * c.d[i], dw += c.w[i];
  out.noise_mm = std::max(dw > 0 ? std::sqrt(d2 / dw) : 0.0, kNoiseFloorMm);
  for (int k = 0; k < 6; ++k) {
    const double lambda = std::max(out.eigenvalues(k), 0.0);
    out.expected_error_mm(k) = lambda > 0 ? out.noise_mm / std::sqrt(wsum * lambda) : std::numeric_limits<double>::infinity();
  }
  Eigen::Matrix<double, 6, 1> s1 = Eigen::Matrix<double, 6, 1>::Zero(), s2 = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();  // Σ w·J·r / Σw: the Gauss–Newton right-hand side
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    if (!(c.w[i] > 0)) continue;
    const geom::Vec3& n = c.np[i].squaredNorm() > 0.25 ? c.np[i] : c.nq[i];
    Eigen::Matrix<double, 6, 1> J;
    J << (c.p[i] - centre).cross(n) / L, n;
    const Eigen::Matrix<double, 6, 1> a2 = (out.eigenvectors.transpose() * J).array().square();
    s1 += c.w[i] * a2, s2 += c.w[i] * c.w[i] * a2.cwiseProduct(a2);
    b += c.w[i] * n.dot(c.q[i] - c.p[i]) * J;
  }
  b /= wsum;
  for (int k = 0; k < 6; ++k) {
    out.support(k) = s2(k) > 0 ? s1(k) * s1(k) / s2(k) : 0;
    const double lambda = out.eigenvalues(k);
    out.unsettled_mm(k) = lambda > 0 ? std::abs(out.eigenvectors.col(k).dot(b)) / lambda : 0;
  }
  for (int k = 0; k < 6; ++k) {
    const double ratio = top > 0 ? std::max(out.eigenvalues(k), 0.0) / top : 0;
    const bool settled = !weak.settled || out.unsettled_mm(k) <= std::max(kUnsettledMm, 3 * out.expected_error_mm(k));
    if (ratio >= weak.ratio && out.expected_error_mm(k) <= weak.mm && out.support(k) >= kMinSupport && settled) continue;
    const Eigen::Matrix<double, 6, 1> v = out.eigenvectors.col(k);
    WeakDirection w;
    w.translation = v.tail<3>().norm() >= v.head<3>().norm();
    w.axis = (w.translation ? v.tail<3>() : v.head<3>()).normalized();
    if (w.axis.maxCoeff() < -w.axis.minCoeff()) w.axis = -w.axis;  // largest component positive
    w.ratio = ratio;
    w.index = k;
    w.expected_error_mm = out.expected_error_mm(k);
    w.expected_error_deg = w.expected_error_mm / L * 180 / M_PI;
    w.support = out.support(k);
    char buf[128];
    w.unsettled_mm = out.unsettled_mm(k);
    if (!settled && out.support(k) >= kMinSupport && out.expected_error_mm(k) <= weak.mm)
      std::snprintf(buf, sizeof buf, " (the pairs that agree would move the pose %.2f mm along it: it has not settled)",
                    out.unsettled_mm(k));
    else if (out.support(k) < kMinSupport)
      std::snprintf(buf, sizeof buf, " (seen by about %.0f pair%s only)", out.support(k), out.support(k) < 1.5 ? "" : "s");
    else if (w.translation)
      std::snprintf(buf, sizeof buf, " (expected error %.3g mm from the scan's noise)", w.expected_error_mm);
    else
      std::snprintf(buf, sizeof buf, " (expected error %.3g° from the scan's noise)", w.expected_error_deg);
    w.description = (w.translation ? "translation along " : "rotation about ") + vec_text(w.axis) +
                    (w.translation ? std::string() : " through " + vec_text(centre)) + buf;
    out.weak.push_back(std::move(w));
  }
  return out;
}

Eigen::Isometry3d without_weak_directions(const Eigen::Isometry3d& step, const Conditioning& cond) {
  const double top = cond.eigenvalues(5);
  if (!(top > 0)) return step;
  const Eigen::AngleAxisd aa(step.linear());
  const geom::Vec3& c = cond.centre;
  const double L = cond.length_scale_mm;
  Eigen::Matrix<double, 6, 1> x;
  x << aa.angle() * aa.axis() * L, step * c - c;  // [L·a; displacement of the centre]
  Eigen::Matrix<double, 6, 1> kept = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = 0; k < 6; ++k)
    if (std::none_of(cond.weak.begin(), cond.weak.end(), [&](const WeakDirection& w) { return w.index == k; }))
      kept += cond.eigenvectors.col(k) * cond.eigenvectors.col(k).dot(x);
  const geom::Vec3 a = kept.head<3>() / L;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (a.norm() > 0) out.linear() = Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix();
  out.translation() = c + kept.tail<3>() - out.linear() * c;  // x ↦ R(x − c) + c + t
  return out;
}

}  // namespace seampath::registration::detail
