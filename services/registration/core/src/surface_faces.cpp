// A control point measured against the CAD's own faces where the scan's points alone fix no
// plane (see ScanSurface::intersect_line_on_faces): one stripe across each face gives each
// face's offset along its normal, not its tilt, and the registered CAD knows the tilt.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "surface_impl.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

constexpr double kBandMm = 3;        // a scan point this near a face (along its normal) may be on it
constexpr double kAgreeCos = 0.866;  // … with its normal within 30° of the face's
constexpr double kApartMm = 1;       // … and this far from the other face (beside a corner: either's)
constexpr std::size_t kMinPoints = 6;
constexpr double kMaxRadiusMm = 48;  // stripes at 15° cross a seam every ~77 mm
constexpr double kSeamCaptureMm = 2.5;
constexpr double kMinCosine = 0.2;
constexpr double kOnCornerMm = 0.1;  // a line this near the CAD's corner line is aimed at that corner

struct Offset {
  bool ok = false;
  double delta = 0, variance = 0;  // the face moved by delta along its normal; var(delta), mm²
};

// The median of e, then the mean of those within 3 robust σ of it (σ from the MAD).
Offset robust_offset(std::vector<double>& e) {
  if (e.size() < kMinPoints) return {};
  auto median = [](std::vector<double> v) {
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  const double m = median(e);
  std::vector<double> dev;
  for (const double x : e) dev.push_back(std::abs(x - m));
  const double sigma = std::max(1.4826 * median(dev), 0.005);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (const double x : e)
    if (std::abs(x - m) <= 3 * sigma) sum += x, sum2 += (x - m) * (x - m), ++n;
  if (n < kMinPoints) return {};
  const double var = std::max(sum2 / static_cast<double>(n), sigma * sigma * 0.25);
  return {true, sum / static_cast<double>(n), var / static_cast<double>(n)};
}

// The seam's point of faces with normals nA, nB at their corner c, facing against d.
LineHit seam_hit(const cloud::CornerPoint& c, const Vec3& nA, const Vec3& nB, const Vec3& d) {
  LineHit h;
  h.hit = true, h.seam = true, h.t = c.t, h.point = c.point, h.lateral_mm = c.lateral_mm;
  const Vec3 n = nA + nB;
  h.normal = (n.dot(d) > 0 ? -n : n).normalized();
  return h;
}

}  // namespace

LineHit ScanSurface::intersect_line_on_faces(const Vec3& p, const Vec3& d, double search_mm,
                                             std::span<const ModelFace> faces) const {
  LineHit miss;
  miss.miss = "the scan points around the approach line fit no plane, nor the CAD's faces there";
  if (faces.empty() || faces.size() > 2 || !(search_mm > 0)) return miss;
  const Impl& s = *impl_;
  const bool with_normals = s.cloud.normals.size() == s.cloud.points.size();
  std::vector<std::pair<std::size_t, float>> found;
  std::vector<std::size_t> idx;
  std::vector<double> e;
  // The two faces' seam widens while it gets less noisy and agrees with the narrower: the faces
  // are planes whose tilt the registered CAD gives, so points a few stripes along the seam still
  // measure their offsets (at image noise σ 8, one stripe each side left most points uncertain;
  // with stripes at 15° to the seam, 24 mm still did).
  LineHit widest;
  for (double r = std::max(1.0, s.spacing);; r = std::min(2 * r, kMaxRadiusMm)) {
    idx.clear();
    for (double t = -search_mm - r; t <= search_mm + r; t += r) {  // balls of r·√2 every r cover the cylinder
      found.clear();
      s.within(p + t * d, r * std::sqrt(2.0), found);
      for (const auto& f : found) idx.push_back(f.first);
    }
    std::sort(idx.begin(), idx.end());
    idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
    Offset fit[2];
    // Twice: the second time clear of the other face where it was found, not where the CAD has it.
    for (int pass = 0; pass < 2; ++pass) {
      Offset next[2];
      for (std::size_t k = 0; k < faces.size(); ++k) {
        e.clear();
        for (const std::size_t i : idx) {
          const Vec3& q = s.cloud.points[i];
          const Vec3 rq = q - p;
          const double along = rq.dot(d);
          if (std::abs(along) > search_mm + r || (rq - along * d).squaredNorm() > r * r) continue;
          const double ek = faces[k].normal.dot(q) - faces[k].offset;
          if (std::abs(ek) > kBandMm) continue;
          if (faces.size() == 2) {
            const ModelFace& o = faces[1 - k];
            if (std::abs(o.normal.dot(q) - o.offset - fit[1 - k].delta) < kApartMm) continue;
          }
          if (with_normals && s.cloud.normals[i].squaredNorm() > 0.25 &&
              std::abs(s.cloud.normals[i].normalized().dot(faces[k].normal)) < kAgreeCos)
            continue;
          e.push_back(ek);
        }
        next[k] = robust_offset(e);
      }
      fit[0] = next[0], fit[1] = next[1];
    }
    // Two faces: their corner line's point nearest to the line, where it passes near.
    if (faces.size() == 2 && fit[0].ok && fit[1].ok) {
      const Vec3 &nA = faces[0].normal, &nB = faces[1].normal;
      const auto corner = cloud::corner_point(nA, faces[0].offset + fit[0].delta, nB, faces[1].offset + fit[1].delta, p, d);
      if (corner && corner->lateral_mm <= kSeamCaptureMm && std::abs(corner->t) <= search_mm) {
        LineHit h = seam_hit(*corner, nA, nB, d);
        h.covariance = corner->covariance(fit[0].variance, fit[1].variance);
        if (widest.hit && !(h.covariance.trace() < widest.covariance.trace())) return widest;
        // A wider fit that moves the seam beyond both fits' noise: the faces are not the CAD's
        // planes out there (a plate tilted or bent, which a wide fit averages away) or the
        // narrower fit was off. Neither is trusted: the narrower stands, their distance added
        // to its covariance (as where the scan's own fit and the moved faces disagree).
        const Vec3 apart = h.point - widest.point;
        if (widest.hit && apart.norm() > 3 * std::sqrt(h.covariance.trace() + widest.covariance.trace())) {
          widest.covariance += apart * apart.transpose();
          return widest;
        }
        widest = h;
        if (r >= kMaxRadiusMm) return widest;
        continue;
      }
    }
    if (widest.hit) return widest;
    // One of two faces found: a wider cylinder may reach the other's points.
    if (faces.size() == 2 && fit[0].ok != fit[1].ok && r < kMaxRadiusMm) continue;
    // Still one, where the point is the CAD's corner of the two (a fillet's, not a butt joint's
    // pick beside a plate's edge): the seam of the measured face and the other where the
    // registered CAD has it. Across the seam that moves the point by the measured offset, where
    // the line's crossing with the one face moves it by offset / cos (and off the other face).
    const auto on_corner = [&] {
      const auto c = cloud::corner_point(faces[0].normal, faces[0].offset, faces[1].normal, faces[1].offset, p, d);
      return c && c->lateral_mm <= kOnCornerMm;
    };
    if (faces.size() == 2 && fit[0].ok != fit[1].ok && on_corner()) {
      const int m = fit[0].ok ? 0 : 1, o = 1 - m;
      const ModelFace &fm = faces[static_cast<std::size_t>(m)], &fo = faces[static_cast<std::size_t>(o)];
      const auto corner = cloud::corner_point(fm.normal, fm.offset + fit[m].delta, fo.normal, fo.offset, p, d);
      if (corner && corner->lateral_mm <= kSeamCaptureMm && std::abs(corner->t) <= search_mm) {
        LineHit h = seam_hit(*corner, fm.normal, fo.normal, d);
        h.covariance = fit[m].variance * corner->gA * corner->gA.transpose();
        h.registered_normal = fo.normal, h.registered_gain = corner->gB;
        return h;
      }
    }
    // Otherwise the face the line meets most squarely among those found.
    int best = -1;
    for (std::size_t k = 0; k < faces.size(); ++k)
      if (fit[k].ok && std::abs(faces[k].normal.dot(d)) >= kMinCosine &&
          (best < 0 || std::abs(faces[k].normal.dot(d)) > std::abs(faces[static_cast<std::size_t>(best)].normal.dot(d))))
        best = static_cast<int>(k);
    if (best >= 0) {
      const ModelFace& f = faces[static_cast<std::size_t>(best)];
      const double c = f.normal.dot(d), t = (f.offset + fit[best].delta - f.normal.dot(p)) / c;
      if (std::abs(t) <= search_mm) {
        LineHit h;
        h.hit = true, h.t = t, h.point = p + t * d;
        h.normal = c > 0 ? Vec3(-f.normal) : f.normal;
        h.covariance = fit[best].variance / (c * c) * d * d.transpose();
        return h;
      }
    }
    if (r >= kMaxRadiusMm) break;
  }
  return miss;
}

double ScanSurface::median_offset(const Vec3& p, const Vec3& n, std::size_t k, double radius_mm,
                                  const std::function<bool(std::size_t)>& keep) const {
  const Impl& s = *impl_;
  constexpr std::size_t kMaxK = Impl::kMaxK;
  std::size_t idx[kMaxK];
  double d2[kMaxK];
  const std::size_t found = s.knn_within(p, std::min(k, kMaxK), radius_mm, idx, d2);
  double e[kMaxK];
  std::size_t kept = 0;
  for (std::size_t j = 0; j < found; ++j) {
    if (!keep || keep(idx[j])) e[kept++] = n.dot(s.cloud.points[idx[j]] - p);
  }
  if (kept == 0) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(e, e + kept / 2, e + kept);
  return e[kept / 2];
}

}  // namespace seampath::registration
