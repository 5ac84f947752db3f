// Global residuals (paper §6, DESIGN.md §2): point-to-surface distance of each registered CAD
// sample point, those without scan surface within the gate excluded and counted.
#include "seampath/registration/residuals.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cmath>
#include <limits>
#include <memory>

#include "icp_internal.hpp"
#include "parallel.hpp"
#include "surface_impl.hpp"
#include "validation.hpp"

namespace seampath::registration {
namespace {
constexpr double kPlaneTrustCos = 0.966;  // 15°: a scan plane tilted more from the CAD's is not its data
constexpr std::size_t kNearPoints = 8;
constexpr double kFarMm = 2;  // a sample this far sideways from its nearest scan point is between stripes
constexpr double kOwnFaceCos = 0.866;  // 30°: a scan point on a CAD face of another orientation is not this face's

// The registered CAD sample's own faces: which sample is nearest a scan point, so that a scan
// point beside a face's edge, nearer the next face, does not count as the first face's data.
class SampleIndex {
 public:
  SampleIndex(const SampleIndex&) = delete;
  SampleIndex& operator=(const SampleIndex&) = delete;
  SampleIndex(const std::vector<geom::Vec3>& points, const Eigen::Isometry3d& T)
      : origin_(points.empty() ? geom::Vec3::Zero() : geom::Vec3(T * points.front())) {
    pts_.reserve(points.size());
    for (const auto& p : points) pts_.push_back((T * p - origin_).cast<float>());
    adaptor_ = {pts_.data(), pts_.size()};  // the tree keeps a reference to it
    tree_ = std::make_unique<detail::KdTree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree_->buildIndex();
  }
  [[nodiscard]] std::size_t nearest(const geom::Vec3& q) const {
    const Eigen::Vector3f f = (q - origin_).cast<float>();
    std::size_t index = 0;
    float d2 = 0;
    tree_->knnSearch(f.data(), 1, &index, &d2);
    return index;
  }

 private:
  geom::Vec3 origin_;
  std::vector<Eigen::Vector3f> pts_;
  detail::PointsAdaptor adaptor_;
  std::unique_ptr<detail::KdTree> tree_;
};
}  // namespace

ResidualStats residual_stats(const std::vector<double>& distances_mm) {
  std::vector<double> d;
  d.reserve(distances_mm.size());
  for (const double x : distances_mm)
    if (!std::isnan(x)) d.push_back(x);
  ResidualStats s;
  if (d.empty()) return s;
  double sum = 0, sum2 = 0;
  for (const double x : d) sum += x, sum2 += x * x, s.max_mm = std::max(s.max_mm, x);
  const auto n = static_cast<double>(d.size());
  s.mean_mm = sum / n;
  s.rmse_mm = std::sqrt(sum2 / n);
  // Nearest-rank percentiles: the median of an even count is the upper middle value.
  auto rank = [&](double f) {
    const auto k = static_cast<std::size_t>(std::clamp(std::ceil(f * n) - 1, 0.0, n - 1));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
    return d[k];
  };
  s.median_mm = rank(0.5);
  s.p95_mm = rank(0.95);
  return s;
}

tl::expected<SurfaceResiduals, Error> surface_residuals(const std::vector<geom::Vec3>& points,
                                                        const Eigen::Isometry3d& T_scan_cad, const ScanSurface& scan,
                                                        const ResidualOptions& options,
                                                        const std::vector<geom::Vec3>& normals) {
  if (auto ok = detail::validate_points(points, 1, "cad_sample.points"); !ok) return tl::unexpected(ok.error());
  if (auto ok = validate_rigid(T_scan_cad, "transform"); !ok) return tl::unexpected(ok.error());
  if (!(options.gate_mm > 0) || !std::isfinite(options.gate_mm))
    return tl::unexpected(Error{ErrorCode::invalid_options, "gate_mm", "gate_mm must be a positive number"});
  SurfaceResiduals r;
  r.distance_mm.assign(points.size(), std::numeric_limits<double>::quiet_NaN());
  if (normals.size() == points.size()) r.offset_mm.assign(points.size(), std::numeric_limits<double>::quiet_NaN());
  // Queries in Morton order: neighbouring queries then walk the same k-d tree nodes and touch
  // the same local planes (a randomly ordered 500k-point sample against a 1M-point scan: 4.3 s
  // in input order). Results go back to the input order.
  const std::vector<std::size_t> order = detail::spatial_order(points);
  const bool check_normals = normals.size() == points.size() && options.max_normal_angle_deg < 180;
  // The scan points themselves are the data on a plain cloud (a mesh's triangles and surfels are
  // surfaces of their own, matched exactly).
  const bool use_cad_normal = check_normals && !scan.has_mesh() && scan.surfel_count() == 0;
  const double min_cos = std::cos(options.max_normal_angle_deg * M_PI / 180);
  std::vector<std::uint8_t> between(use_cad_normal ? points.size() : 0);  // judged from the nearest points (below)
  // Each query is hinted with the last match's nearest scan point (ScanSurface::closest): in
  // Morton order that is usually a neighbour's, so most queries skip the k-d tree.
  detail::parallel_chunks(points.size(), options.threads, [&](unsigned, std::size_t b, std::size_t e) {
    std::size_t hint = ScanSurface::kNoHint;
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t i = order[k];
      const SurfaceMatch m = scan.closest(T_scan_cad * points[i], options.gate_mm, hint);
      if (!m.found) continue;
      hint = m.nearest;
      // Scan normals face the sensor, CAD normals out of the part: the same face agrees in sign.
      const geom::Vec3 n_cad = check_normals ? geom::Vec3(T_scan_cad.linear() * normals[i]) : geom::Vec3::Zero();
      if (check_normals && n_cad.dot(m.normal) < min_cos * normals[i].norm()) continue;
      r.distance_mm[i] = m.distance_mm;
      if (!(n_cad.squaredNorm() > 0.25)) continue;
      const geom::Vec3 n = n_cad.normalized(), p = T_scan_cad * points[i];
      r.offset_mm[i] = n.dot(m.point - p);
      // On a plain cloud the match is the foot on the nearest points' plane, whose normal comes
      // from the scan: where stripes lie far apart and a point's neighbours across are on
      // another face, that normal is a guess (40° off on stripes oblique to a seam), and a sample
      // 5 mm beside the stripe then looks millimetres off. Where the two normals differ by more
      // than 15°, the median offset of the nearest few scan points from the CAD's own tangent
      // plane is what the scan says about the CAD (noisier than the plane, which averages its
      // neighbours, so only there; a median, which ignores the odd point of another face). The
      // same between stripes, where the sample lies millimetres beside its nearest points and a
      // plane's tilt error of a few degrees, times that distance, would count as the CAD's.
      if (!use_cad_normal) continue;
      const geom::Vec3 beside = m.source - p;  // the nearest scan point itself
      if (n.dot(m.normal) < kPlaneTrustCos || (beside - beside.dot(n) * n).squaredNorm() > kFarMm * kFarMm) between[i] = 1;
    }
  });
  std::vector<std::size_t> judged;
  for (std::size_t k = 0; k < between.size(); ++k)
    if (between[order[k]]) judged.push_back(order[k]);
  if (!judged.empty()) {
    // Only the scan points on the sample's own face count (not the next face's, beside an edge):
    // each scan point's face is that of its nearest CAD sample, found once per scan point.
    const SampleIndex samples(points, T_scan_cad);
    std::vector<std::atomic<std::int32_t>> owner(scan.cloud().points.size());
    for (auto& o : owner) o.store(-1, std::memory_order_relaxed);
    detail::parallel_chunks(judged.size(), options.threads, [&](unsigned, std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const std::size_t i = judged[k];
        const geom::Vec3 n = (T_scan_cad.linear() * normals[i]).normalized(), p = T_scan_cad * points[i];
        const auto on_this_face = [&](std::size_t q) {
          std::int32_t j = owner[q].load(std::memory_order_relaxed);
          if (j < 0) owner[q].store(j = static_cast<std::int32_t>(samples.nearest(scan.cloud().points[q])), std::memory_order_relaxed);
          const auto ju = static_cast<std::size_t>(j);
          return (T_scan_cad.linear() * normals[ju]).dot(n) >= kOwnFaceCos * normals[ju].norm();
        };
        const double off = scan.median_offset(p, n, kNearPoints, options.gate_mm, on_this_face);
        // NaN: no scan of this face here.
        r.distance_mm[i] = std::isfinite(off) ? std::abs(off) : std::numeric_limits<double>::quiet_NaN();
        r.offset_mm[i] = off;
      }
    });
  }
  for (const double x : r.distance_mm) (std::isnan(x) ? r.excluded : r.used)++;
  r.coverage = static_cast<double>(r.used) / static_cast<double>(points.size());
  r.stats = residual_stats(r.distance_mm);
  return r;
}

}  // namespace seampath::registration
