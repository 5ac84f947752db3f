// The line through a registered weld point along its approach vector, met with the scanned
// surface (paper §6). The scan points around the line decide (cloud::probe_line_growing: planes
// fitted to them, a seam's corner where the line passes one): a stripe scan often has no
// triangles at a fillet's corner, and its points are there. A scanned mesh's triangles answer
// only where the points give nothing (exact ray casting both ways, raycast::RayScene).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "surface_impl.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

LineHit cross_mesh(const ScanSurface::Impl& s, const Vec3& p, const Vec3& d, double search) {
  LineHit best;
  for (const double sign : {1.0, -1.0}) {
    const raycast::RayHit h = s.rays->intersect(raycast::Ray{p, sign * d}, 0, search);
    if (h.hit && (!best.hit || h.t < std::abs(best.t))) {
      best = LineHit{};
      best.hit = true, best.t = sign * h.t, best.point = p + sign * h.t * d, best.normal = h.normal;
    }
  }
  return best;
}

}  // namespace

LineHit ScanSurface::intersect_line(const Vec3& p, const Vec3& d, double search_mm, cloud::LineProbeOptions probe) const {
  const Impl& s = *impl_;
  if (!(probe.radius_mm > 0)) probe.radius_mm = std::max(1.0, s.spacing);
  probe.max_radius_mm = std::max(probe.max_radius_mm, probe.radius_mm);
  std::vector<std::pair<std::size_t, float>> found;
  const cloud::PointsNear near = [&](const Vec3& c, double r, std::vector<std::size_t>& out) {
    found.clear();
    s.within(c, r, found);
    for (const auto& f : found) out.push_back(f.first);
  };
  const cloud::LineProbe pr = cloud::probe_line_growing(s.cloud.points, s.cloud.normals, near, p, d, search_mm, probe);
  if (pr.hit) return LineHit{true, pr.t, pr.point, pr.normal, pr.seam, pr.lateral_mm, {}, pr.covariance};
  if (s.mesh) {
    LineHit h = cross_mesh(s, p, d, search_mm);
    if (h.hit) return h;
  }
  LineHit miss;
  miss.miss = pr.miss;
  return miss;
}

}  // namespace seampath::registration
