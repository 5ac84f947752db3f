// Correspondences of one ICP iteration: every sample point transformed and matched to the
// scanned surface (ScanSurface::closest_tangent: point-to-plane), in parallel chunks over the
// spatially sorted sample; then robust weights (Tukey or Huber, scale from the MAD).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "icp_internal.hpp"
#include "parallel.hpp"

namespace seampath::registration::detail {
namespace {

// 10 bits → every third bit of 30.
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ff;
  v = (v | v << 16) & 0x030000ffu;
  v = (v | v << 8) & 0x0300f00fu;
  v = (v | v << 4) & 0x030c30c3u;
  v = (v | v << 2) & 0x09249249u;
  return v;
}

}  // namespace

std::vector<std::size_t> spatial_order(const std::vector<geom::Vec3>& pts) {
  geom::Aabb box;
  for (const auto& p : pts) box.extend(p);
  const double extent = std::max(box.extent().maxCoeff(), 1e-12);
  const double scale = 1023.0 / extent;
  // 30-bit Morton codes (1024 cells an axis: a cell holds a few points of a 1M-point sample)
  // with the index in the low half, sorted by an LSD radix sort on the code, 10 bits a pass:
  // three linear passes instead of std::sort's n log n (50 ms for 500k points here).
  const std::size_t n = pts.size();
  std::vector<std::uint64_t> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d g = (pts[i] - box.min) * scale;
    const std::uint32_t code = spread_bits(static_cast<std::uint32_t>(g.x())) | spread_bits(static_cast<std::uint32_t>(g.y())) << 1 |
                               spread_bits(static_cast<std::uint32_t>(g.z())) << 2;
    a[i] = std::uint64_t{code} << 32 | static_cast<std::uint32_t>(i);
  }
  for (int shift = 32; shift < 62; shift += 10) {
    std::array<std::size_t, 1025> start{};
    for (const std::uint64_t v : a) ++start[((v >> shift) & 0x3ff) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (const std::uint64_t v : a) b[start[(v >> shift) & 0x3ff]++] = v;
    a.swap(b);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(a[i]);
  return order;
}

void find_correspondences(const std::vector<geom::Vec3>& pts, const std::vector<geom::Vec3>& normals,
                          const Eigen::Isometry3d& T, const ScanSurface& scan, double gate_mm, double min_normal_cos,
                          bool cad_plane, unsigned threads, Correspondences& out) {
  const std::size_t n = pts.size();
  out.p.resize(n), out.q.resize(n), out.np.resize(n), out.nq.resize(n), out.d.resize(n), out.valid.resize(n);
  out.w.assign(n, 0.0);
  const Eigen::Matrix3d R = T.linear();
  const bool has_normals = normals.size() == n;
  std::vector<std::size_t> counts(resolve_threads(threads, n), 0);
  parallel_chunks(n, threads, [&](unsigned k, std::size_t b, std::size_t e) {
    std::size_t c = 0;
    for (std::size_t i = b; i < e; ++i) {
      const geom::Vec3 p = T * pts[i];
      const SurfaceMatch m = scan.closest_tangent(p, gate_mm);
      out.p[i] = p;
      out.valid[i] = m.found ? 1 : 0;
      out.np[i] = has_normals ? geom::Vec3(R * normals[i]) : geom::Vec3::Zero();
      if (!m.found) continue;
      // Compatible normals only (Rusinkiewicz & Levoy 2001), where asked (IcpOptions::
      // max_normal_angle_deg). Unsigned: a cloud's estimated normals have no known side.
      if (has_normals && m.normal.squaredNorm() > 0.25 && out.np[i].squaredNorm() > 0.25 &&
          std::abs(out.np[i].dot(m.normal)) < min_normal_cos * out.np[i].norm() * m.normal.norm()) {
        out.valid[i] = 0;
        continue;
      }
      if (cad_plane && out.np[i].squaredNorm() > 0.25) {
        // The scan point's distance from the CAD's tangent plane (exact on a planar face, however
        // far along it the point lies), not the CAD point's from the scan point's estimated one.
        const geom::Vec3 n = out.np[i].normalized();
        const double h = n.dot(p - m.source);
        if (std::abs(h) > gate_mm) {
          out.valid[i] = 0;
          continue;
        }
        out.q[i] = p - h * n, out.nq[i] = n, out.d[i] = std::abs(h);
      } else {
        out.q[i] = m.point, out.nq[i] = m.normal, out.d[i] = m.distance_mm;
      }
      ++c;
    }
    counts[k] = c;
  });
  out.count = std::accumulate(counts.begin(), counts.end(), std::size_t{0});
}

double rmse_of(const Correspondences& c) {
  double sum = 0;
  for (std::size_t i = 0; i < c.d.size(); ++i)
    if (c.valid[i]) sum += c.d[i] * c.d[i];
  return c.count ? std::sqrt(sum / static_cast<double>(c.count)) : 0.0;
}

double robust_weights(Correspondences& c, const IcpOptions& o) {
  const std::size_t n = c.d.size();
  double scale = o.kernel_scale_mm;
  if (o.kernel != RobustKernel::none && scale <= 0) {
    std::vector<double> r;
    r.reserve(c.count);
    for (std::size_t i = 0; i < n; ++i)
      if (c.valid[i]) r.push_back(c.d[i]);
    const auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
    std::nth_element(r.begin(), mid, r.end());
    const double sigma = 1.4826 * (r.empty() ? 0.0 : *mid);  // robust σ from the MAD about 0
    scale = (o.kernel == RobustKernel::tukey ? 4.685 : 1.345) * sigma;
    scale = std::clamp(scale, o.min_kernel_scale_mm, std::max(o.min_kernel_scale_mm, o.max_correspondence_mm));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!c.valid[i]) {
      c.w[i] = 0;
      continue;
    }
    const double x = c.d[i];
    switch (o.kernel) {
      case RobustKernel::none: c.w[i] = 1; break;
      case RobustKernel::huber: c.w[i] = x <= scale ? 1 : scale / x; break;
      case RobustKernel::tukey: {
        const double u = x / scale;
        c.w[i] = u < 1 ? (1 - u * u) * (1 - u * u) : 0;
        break;
      }
    }
  }
  return scale;
}

}  // namespace seampath::registration::detail
