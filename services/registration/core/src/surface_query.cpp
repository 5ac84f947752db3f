// ScanSurface::closest, the point-to-surface query of ICP, residuals and control points: the
// candidates (from a hint's neighbours or the k-d tree), then the plane rule of the core README.
#include <cmath>
#include <limits>

#include "seampath/registration/scan_surface.hpp"
#include "surface_impl.hpp"

namespace seampath::registration {

using geom::Vec3;

SurfaceMatch ScanSurface::closest(const Vec3& p, double gate_mm) const { return closest(p, gate_mm, kNoHint); }

SurfaceMatch ScanSurface::closest(const Vec3& p, double gate_mm, std::size_t hint) const {
  const Impl& s = *impl_;
  SurfaceMatch m;
  if (s.mesh) {
    const std::optional<raycast::ClosestPoint> c = s.rays->closest_point(p, gate_mm);
    if (!c) return m;
    const Vec3& n = s.mesh->face_normals[c->triangle];
    const Vec3 d = p - c->point;
    // Past the border of the scanned mesh the closest point is on a boundary edge, off to the side.
    if ((d - d.dot(n) * n).norm() > s.max_lateral) return m;
    const auto& tri = s.mesh->triangles[c->triangle];
    std::size_t best = static_cast<std::size_t>(tri[0]);
    for (int j = 1; j < 3; ++j) {
      const auto v = static_cast<std::size_t>(tri[j]);
      if ((s.cloud.points[v] - c->point).squaredNorm() < (s.cloud.points[best] - c->point).squaredNorm()) best = v;
    }
    return SurfaceMatch{true, c->point, n, d.norm(), best, c->point};
  }
  // The nearest point's plane, unless a point a little further lies on another surface (another
  // normal) that passes closer: near an edge the very nearest point may lie on the other face.
  // Only other surfaces compete, so on a plain face the noise of the planes is not minimised
  // away (taking the least distance of k planes of one face would bias the RMSE low).
  std::size_t idx[detail::kMaxCandidates];
  double d2[detail::kMaxCandidates];
  double best = std::numeric_limits<double>::infinity();
  // Candidates farther than this cannot pass the gate and lateral tests below (|h| ≤ gate and
  // lateral ≤ max_lateral put the scan point within gate + max_lateral, up to the offset of its
  // plane's centre along the normal, covered by one spacing): the search stops there.
  const double reach = gate_mm + s.max_lateral + s.spacing;
  auto offer = [&](std::size_t i, const ScanSurface::Impl::Plane& pl) {
    const double h = (p - pl.centre).dot(pl.normal);
    const Vec3 to_point = p - s.cloud.points[i];
    const double lateral = (to_point - to_point.dot(pl.normal) * pl.normal).norm();
    if (std::abs(h) > gate_mm || lateral > s.max_lateral || std::abs(h) >= best) return;
    best = std::abs(h);
    m = SurfaceMatch{true, p - h * pl.normal, pl.normal, std::abs(h), i, s.cloud.points[i]};
  };
  // A hint whose plane's wide neighbourhood holds every candidate of p: each of p's c nearest
  // lies within 2·dh + others of the hint (dh: its distance from p; others: its own (c − 1)-th
  // nearest other point), so when that is inside its reach the candidates come from its wide
  // neighbours, not from the tree (the same points; the tree's float order may differ in ties).
  std::size_t found = 0;
  bool hinted = false;
  if (hint < s.cloud.points.size() && s.neighbours) {
    const ScanSurface::Impl::Plane* h = s.computed_plane(hint);
    if (h && h->wide_count > 0 &&
        2 * (p - s.cloud.points[hint]).norm() + static_cast<double>(h->others) < static_cast<double>(h->reach)) {
      found = s.candidates_from(hint, *h, p, reach, idx, d2);
      hinted = true;
    }
  }
  ScanSurface::Impl::Plane first;
  if (!hinted) {
    // The nearest point alone first: near the surface its plane usually decides (Plane::others).
    found = s.knn_within(p, 1, reach, idx, d2);
    if (found == 0 || std::sqrt(d2[0]) > gate_mm + s.max_lateral) return m;
    first = s.plane(idx[0]);
    if (first.flat && 2 * std::sqrt(d2[0]) + static_cast<double>(first.others) < static_cast<double>(first.reach)) {
      offer(idx[0], first);
      return m;
    }
    found = s.knn_within(p, s.candidates, reach, idx, d2);
  }
  if (found == 0 || std::sqrt(d2[0]) > gate_mm + s.max_lateral) return m;
  first = s.plane(idx[0]);
  // Fast path (scan with normals): when the nearest point's wide (2k) neighbourhood holds one
  // surface only and every other candidate lies inside it (closer to the nearest point than its
  // reach), no candidate can be on another surface: the loop below would skip them all.
  // Same result with one plane instead of c (the others' planes need not even be computed).
  if (first.flat) {
    bool inside = true;
    const Vec3& q0 = s.cloud.points[idx[0]];
    const double r2 = static_cast<double>(first.reach) * static_cast<double>(first.reach);
    for (std::size_t j = 1; j < found && inside; ++j) inside = (s.cloud.points[idx[j]] - q0).squaredNorm() < r2;
    if (inside) {
      offer(idx[0], first);
      return m;
    }
  }
  for (std::size_t j = 0; j < found; ++j) {
    const std::size_t i = idx[j];
    const ScanSurface::Impl::Plane pl = j == 0 ? first : s.plane(i);
    if (!pl.ok) continue;
    if (j > 0 && first.ok && std::abs(pl.normal.dot(first.normal)) > detail::kSameSurfaceCos) continue;
    offer(i, pl);
  }
  if (m.found || first.ok) return m;
  // Only line-like neighbourhoods (one stripe): the nearest point itself.
  if (d2[0] > gate_mm * gate_mm) return m;
  return SurfaceMatch{true, s.cloud.points[idx[0]], first.normal, std::sqrt(d2[0]), idx[0], s.cloud.points[idx[0]]};
}

SurfaceMatch ScanSurface::closest_tangent(const Vec3& p, double gate_mm) const {
  const Impl& s = *impl_;
  if (s.mesh || !s.cloud.has_normals()) return closest(p, gate_mm);
  std::size_t i = 0;
  double d2 = 0;
  // Only a point this close can pass the gate and the lateral test below.
  if (s.knn_within(p, 1, gate_mm + s.max_lateral, &i, &d2) == 0) return {};
  const Vec3& n = s.cloud.normals[i];
  const Vec3 to_point = p - s.cloud.points[i];
  const double h = to_point.dot(n);
  if (std::abs(h) > gate_mm || (to_point - h * n).norm() > s.max_lateral) return {};
  return SurfaceMatch{true, p - h * n, n, std::abs(h), i, s.cloud.points[i]};
}

std::size_t ScanSurface::Impl::candidates_from(std::size_t hint, const Plane& h, const Vec3& p, double radius, std::size_t* idx,
                                               double* d2) const {
  const double r = padded(radius);  // knn_within's radius
  const double r2 = r * r;
  std::size_t n = 0;
  auto consider = [&](std::size_t i) {
    const double d = (p - cloud.points[i]).squaredNorm();
    if (d > r2 || (n == candidates && d >= d2[n - 1])) return;
    std::size_t k = n < candidates ? n++ : n - 1;  // insertion into the sorted first `candidates`
    for (; k > 0 && d2[k - 1] > d; --k) d2[k] = d2[k - 1], idx[k] = idx[k - 1];
    d2[k] = d, idx[k] = i;
  };
  const std::uint32_t* nb = &neighbours[hint * wide];
  bool has_hint = false;
  for (std::size_t j = 0; j < h.wide_count; ++j) {
    has_hint = has_hint || nb[j] == hint;
    consider(nb[j]);
  }
  if (!has_hint) consider(hint);
  return n;
}

}  // namespace seampath::registration
