// The line through a registered weld point along its approach vector, crossed with the scanned
// surface (paper §6). Mesh: exact ray casting both ways (raycast::RayScene). Cloud: each scan point
// near the line offers the crossing of the line with its local plane, valid if that crossing lies
// within its neighbourhood (so at a fillet seam a point of one plate does not vote for the other
// plate's plane); the nearest valid crossing wins, and the final point is the crossing with the
// plane fitted (PCA) to the scan points whose crossings agree with it.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "surface_impl.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

constexpr double kMinCosine = 0.2;  // a plane within ~78° of the line is too grazing to cross reliably

LineHit cross_mesh(const ScanSurface::Impl& s, const Vec3& p, const Vec3& d, double search) {
  LineHit best;
  for (const double sign : {1.0, -1.0}) {
    const raycast::RayHit h = s.rays->intersect(raycast::Ray{p, sign * d}, 0, search);
    if (h.hit && (!best.hit || h.t < std::abs(best.t)))
      best = LineHit{true, sign * h.t, p + sign * h.t * d, h.normal};
  }
  return best;
}

LineHit cross_cloud(const ScanSurface::Impl& s, const Vec3& p, const Vec3& d, double search) {
  const double r = std::max(s.spacing, 1e-9);
  // Candidates: scan points within ~r of the line, gathered by radius searches along it.
  std::vector<std::size_t> cand;
  std::vector<std::pair<std::size_t, float>> found;
  for (double t = -search; t <= search + 0.5 * r; t += r) {
    const Vec3 q = p + t * d;
    found.clear();
    s.within(q, 1.5 * r, found);
    for (const auto& f : found) cand.push_back(f.first);
  }
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  struct Vote {
    double t;
    std::size_t i;
  };
  std::vector<Vote> votes;
  for (const std::size_t i : cand) {
    const ScanSurface::Impl::Plane pl = s.plane(i);
    if (!pl.ok) continue;
    const Vec3& n = pl.normal;
    const double cosine = n.dot(d);
    if (std::abs(cosine) < kMinCosine) continue;
    const double t = n.dot(pl.centre - p) / cosine;
    if (std::abs(t) > search) continue;
    if ((p + t * d - s.cloud.points[i]).norm() <= 1.5 * r) votes.push_back({t, i});
  }
  if (votes.empty()) return {};
  const auto nearest = std::min_element(votes.begin(), votes.end(),
                                        [](const Vote& a, const Vote& b) { return std::abs(a.t) < std::abs(b.t); });
  const Vec3 x0 = p + nearest->t * d;
  Vec3 mean = Vec3::Zero();
  std::vector<Vec3> pts;
  for (const Vote& v : votes)
    if ((p + v.t * d - x0).norm() <= r) pts.push_back(s.cloud.points[v.i]);
  for (const Vec3& q : pts) mean += q;
  mean /= static_cast<double>(pts.size());
  const Vec3 nearest_normal = s.plane(nearest->i).normal;
  Vec3 n = nearest_normal;
  if (pts.size() >= 3) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vec3& q : pts) cov += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.eigenvalues()(1) > 1e-3 * eig.eigenvalues()(2)) n = eig.eigenvectors().col(0).normalized();
  }
  const double cosine = n.dot(d);
  if (std::abs(cosine) < kMinCosine) return {};
  const double t = n.dot(mean - p) / cosine;
  if (std::abs(t) > search) return {};
  if (n.dot(nearest_normal) < 0) n = -n;
  return LineHit{true, t, p + t * d, n};
}

}  // namespace

LineHit ScanSurface::intersect_line(const Vec3& p, const Vec3& d, double search_mm) const {
  return impl_->mesh ? cross_mesh(*impl_, p, d, search_mm) : cross_cloud(*impl_, p, d, search_mm);
}

}  // namespace seampath::registration
