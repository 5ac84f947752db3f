// The three ICP updates. All are linearised about the weighted centroid c of the current pairs
// so that the 6×6 systems are well scaled; sums run in parallel chunks and are added in chunk
// order (deterministic for a given thread count).
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "icp_internal.hpp"
#include "parallel.hpp"

namespace seampath::registration::detail {
namespace {

using geom::Vec3;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Below this many pairs the sums run on the calling thread: a pass is ~1–2 ms on one core for
// 100k pairs, less than starting and joining a second thread costs on a loaded machine (measured:
// the solve phase took 5–10× longer on 2 threads than on 1 with other builds running).
constexpr std::size_t kParallelReduceMin = 400000;

template <class Acc, class Fn>
Acc reduce(const Correspondences& c, unsigned threads, Fn&& add) {
  if (c.p.size() < kParallelReduceMin) threads = 1;
  std::vector<Acc> part(resolve_threads(threads, c.p.size()));
  parallel_chunks(c.p.size(), threads, [&](unsigned k, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      if (c.w[i] > 0) add(part[k], i);
  });
  Acc total = part[0];
  for (std::size_t k = 1; k < part.size(); ++k) total += part[k];
  return total;
}

struct Centroids {
  Vec3 p = Vec3::Zero(), q = Vec3::Zero();
  double w = 0;
  Centroids& operator+=(const Centroids& o) {
    p += o.p, q += o.q, w += o.w;
    return *this;
  }
};
// Σ w·J·Jᵀ (its 21 upper entries, row by row) and Σ w·r·J: plain multiply-adds the compiler
// unrolls; Eigen's selfadjoint rankUpdate took ~40 ns a pair, 4 ms an iteration at 100k pairs.
struct Normal6 {
  std::array<double, 21> upper{};
  Vec6 b = Vec6::Zero();
  void add(const Vec6& J, double w, double r) {
    const Vec6 wJ = w * J;
    int k = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) upper[static_cast<std::size_t>(k++)] += wJ(i) * J(j);
    b += r * wJ;
  }
  [[nodiscard]] Mat6 A() const {
    Mat6 m;
    int k = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) m(i, j) = m(j, i) = upper[static_cast<std::size_t>(k++)];
    return m;
  }
  Normal6& operator+=(const Normal6& o) {
    for (std::size_t k = 0; k < upper.size(); ++k) upper[k] += o.upper[k];
    b += o.b;
    return *this;
  }
};
struct Cross3 {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Cross3& operator+=(const Cross3& o) {
    H += o.H;
    return *this;
  }
};

// Rotation vector → rotation (Rodrigues via AngleAxis); identity for a zero vector.
Eigen::Matrix3d rotation_of(const Vec3& a) {
  const double angle = a.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, a / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

// A x = −b for x = [rotation; translation], solved in the eigenbasis of A scaled so that both
// halves are in millimetres (rotation × length_mm). Directions whose eigenvalue is below
// kNullRatio × the largest get no update: the scan does not constrain them (two plates meeting
// at a straight seam leave the slide along the seam free), and a plain solve would let noise
// and the sample's edges drive the pose along them by millimetres. They keep the initial
// guess (the nominal placement), and the conditioning report names them.
constexpr double kNullRatio = 1e-3;

std::optional<Vec6> solve6(const Normal6& s, double length_mm, double null_ratio) {
  Vec6 scale;
  scale << Vec3::Constant(1 / length_mm), Vec3::Ones();
  const Mat6 A = scale.asDiagonal() * s.A() * scale.asDiagonal();
  const Vec6 b = scale.asDiagonal() * s.b;
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(A);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Vec6& lambda = eig.eigenvalues();  // ascending
  if (!(lambda(5) > 0)) return std::nullopt;
  Vec6 y = Vec6::Zero();
  for (int k = 0; k < 6; ++k) {
    if (lambda(k) > std::max(kNullRatio, null_ratio) * lambda(5)) y(k) = -eig.eigenvectors().col(k).dot(b) / lambda(k);
  }
  const Vec6 x = scale.asDiagonal() * (eig.eigenvectors() * y);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

// RMS distance of the pairs' sample points from the centre: the length that makes rotation and
// translation comparable.
double length_scale(const Correspondences& c, const Vec3& centre) {
  double sum = 0, w = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    if (c.w[i] > 0) sum += c.w[i] * (c.p[i] - centre).squaredNorm(), w += c.w[i];
  }
  return w > 0 && sum > 0 ? std::sqrt(sum / w) : 1.0;
}

// Paper eq. 10: argmin Σ w|R·p + t − q|², closed form (weighted Kabsch / Umeyama without scale).
std::optional<Eigen::Isometry3d> point_to_point(const Correspondences& c, const Centroids& m, unsigned threads) {
  const Cross3 s = reduce<Cross3>(c, threads, [&](Cross3& a, std::size_t i) {
    a.H += c.w[i] * (c.p[i] - m.p) * (c.q[i] - m.q).transpose();
  });
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(s.H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) <= 1e-12 * svd.singularValues()(0)) return std::nullopt;  // collinear pairs
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  Eigen::Isometry3d dT = Eigen::Isometry3d::Identity();
  dT.linear() = svd.matrixV() * D * svd.matrixU().transpose();
  dT.translation() = m.q - dT.linear() * m.p;
  return dT;
}

// The Gauss–Newton step of a linearised objective: Σ w·J·Jᵀ x = −Σ w·r·J over the pairs for
// which row(i, J, r) gives a row (Jacobian J, residual r), solved by solve6.
template <class Row>
std::optional<Vec6> solve_linearised(const Correspondences& c, const Vec3& centre, unsigned threads, double null_ratio,
                                     Row&& row) {
  const Normal6 s = reduce<Normal6>(c, threads, [&](Normal6& a, std::size_t i) {
    Vec6 J;
    double r = 0;
    if (row(i, J, r)) a.add(J, c.w[i], r);
  });
  return solve6(s, length_scale(c, centre), null_ratio);
}

// Linearised n_q·(R·p + t − q) with R ≈ I + [a]×, about c: J = [(p − c)×n; n].
std::optional<Eigen::Isometry3d> point_to_plane(const Correspondences& c, const Vec3& centre, unsigned threads,
                                               double null_ratio) {
  const auto x = solve_linearised(c, centre, threads, null_ratio, [&](std::size_t i, Vec6& J, double& r) {
    const Vec3& n = c.nq[i];
    J << (c.p[i] - centre).cross(n), n;
    r = n.dot(c.p[i] - c.q[i]);
    return true;
  });
  if (!x) return std::nullopt;
  Eigen::Isometry3d dT = Eigen::Isometry3d::Identity();
  dT.linear() = rotation_of(x->head<3>());
  dT.translation() = centre + x->tail<3>() - dT.linear() * centre;
  return dT;
}

// Paper eq. 9, Rusinkiewicz 2019: (R·p − R⁻¹·q)·(n_p + n_q) with both points rotated by half the
// angle; linearised in ã = a·tan θ, t̃ = t / cos θ, applied as R·T(t)·R about c.
std::optional<Eigen::Isometry3d> symmetric(const Correspondences& c, const Vec3& centre, unsigned threads,
                                          double null_ratio) {
  const auto x = solve_linearised(c, centre, threads, null_ratio, [&](std::size_t i, Vec6& J, double& r) {
    const Vec3 nq = c.nq[i].dot(c.np[i]) < 0 ? Vec3(-c.nq[i]) : c.nq[i];
    const Vec3 n = c.np[i] + nq;
    if (n.squaredNorm() < 1e-12) return false;
    J << ((c.p[i] - centre) + (c.q[i] - centre)).cross(n), n;
    r = n.dot(c.p[i] - c.q[i]);
    return true;
  });
  if (!x) return std::nullopt;
  const Vec3 at = x->head<3>();
  const double theta = std::atan(at.norm());
  const Eigen::Matrix3d R = theta > 0 ? Eigen::AngleAxisd(theta, at.normalized()).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
  const Vec3 t = x->tail<3>() * std::cos(theta);
  Eigen::Isometry3d dT = Eigen::Isometry3d::Identity();
  dT.linear() = R * R;
  dT.translation() = centre + R * t - R * R * centre;  // x ↦ c + R·(R·(x − c) + t)
  return dT;
}

}  // namespace

std::optional<Eigen::Isometry3d> solve_step(const Correspondences& c, IcpMethod method, unsigned threads,
                                           double null_ratio) {
  const Centroids m = reduce<Centroids>(c, threads, [&](Centroids& a, std::size_t i) {
    a.p += c.w[i] * c.p[i], a.q += c.w[i] * c.q[i], a.w += c.w[i];
  });
  if (!(m.w > 0)) return std::nullopt;
  const Centroids mean{m.p / m.w, m.q / m.w, 1};
  switch (method) {
    case IcpMethod::point_to_point: return point_to_point(c, mean, threads);
    case IcpMethod::point_to_plane: return point_to_plane(c, mean.p, threads, null_ratio);
    case IcpMethod::symmetric: return symmetric(c, mean.p, threads, null_ratio);
  }
  return std::nullopt;
}

}  // namespace seampath::registration::detail
