// Paper §6: control points moved along their registered approach vectors onto the scan.
#include "seampath/registration/control_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <string>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/icp.hpp"

namespace seampath::registration {
namespace {
constexpr double kPlaneAgreesMm = 0.3;  // a plane's crossing this near the CAD's corner on the scan is that corner's
constexpr double kPastPointsMm = 0.5;   // a plane's crossing this far past its points across the seam is not on it
constexpr double kAlongWindowMm = 40;   // the plane's points counted within this along the seam (stripes 15° to a
                                        // seam cross it every ~77 mm: one of them within ±40 mm)
constexpr double kAcrossWindowMm = 10;
constexpr std::size_t kMaxWindowPoints = 20000;  // the work per control point, bounded
constexpr double kPlaneBandMm = 0.5;  // clear of a stripe dipping into a gap (its wall), 1.25σ at image noise σ 8

// How far a plane's crossing x lies past the scan's points on that plane, across the seam
// (tangent t): the depth of x in the empty interval of the points' across coordinates around it,
// where that interval stands out (more than twice as wide as any other in the window); 0 where
// points surround x, none are near, or the points come in rows with gaps alike (a LiDAR's lines
// along the seam, surfels' grid). Stripes sample a face densely across a seam whatever their
// angle (a point every ~0.25 mm along each), so an interval that stands out is a gap or an edge
// of the real part: a butt joint's gap where the plates are not where the CAD has them. A
// tangent k° off the seam smears the interval by up to 40·tan k mm: a gap then goes unseen;
// points cannot be smeared into an empty interval that is not there.
double past_points_mm(const ScanSurface& scan, const geom::Vec3& x, const geom::Vec3& n, const geom::Vec3& tangent) {
  if (!(n.norm() > 0.5)) return 0;
  const geom::Vec3 nn = n.normalized();
  geom::Vec3 t = tangent - tangent.dot(nn) * nn;
  if (!(t.norm() > 1e-9)) return 0;
  t.normalize();
  const geom::Vec3 a = nn.cross(t);
  std::vector<double> across;
  const std::vector<geom::Vec3> near = scan.points_within(x, std::hypot(kAlongWindowMm, kAcrossWindowMm));
  // A dense scan's window is thinned evenly (the tree's order is spatial, not along any line):
  // 20,000 points leave its across coordinates far denser than the 0.5 mm asked.
  const std::size_t stride = std::max<std::size_t>(1, (near.size() + kMaxWindowPoints - 1) / kMaxWindowPoints);
  for (std::size_t i = 0; i < near.size(); i += stride) {
    const geom::Vec3 r = near[i] - x;
    if (std::abs(r.dot(nn)) > kPlaneBandMm || std::abs(r.dot(t)) > kAlongWindowMm) continue;
    if (const double s = r.dot(a); std::abs(s) <= kAcrossWindowMm) across.push_back(s);
  }
  if (across.empty()) return 0;
  std::sort(across.begin(), across.end());
  const auto above = std::lower_bound(across.begin(), across.end(), 0.0);
  const double hi = above == across.end() ? kAcrossWindowMm : *above;
  const double lo = above == across.begin() ? -kAcrossWindowMm : *(above - 1);
  double other = 0;  // the widest other empty interval
  for (std::size_t k = 1; k < across.size(); ++k)
    if (across[k - 1] >= hi || across[k] <= lo) other = std::max(other, across[k] - across[k - 1]);
  if (!(hi - lo > 2 * other)) return 0;
  return std::min(-lo, hi);
}
}  // namespace

tl::expected<std::vector<TranslatedControlPoint>, Error> translate_control_points(
    std::span<const path::ControlPointFrames> points, const Eigen::Isometry3d& T, const ScanSurface& scan,
    const ControlPointOptions& options, const FacesAt& faces_at) {
  if (auto ok = validate_rigid(T, "transform"); !ok) return tl::unexpected(ok.error());
  if (!(options.search_mm > 0) || !std::isfinite(options.search_mm))
    return tl::unexpected(Error{ErrorCode::invalid_options, "search_mm", "search_mm must be a positive number"});
  std::vector<TranslatedControlPoint> out;
  out.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& cp = points[k];
    const std::string field = "control_points[" + std::to_string(k) + "]";
    if (!cp.weld.allFinite() || !cp.u.allFinite() || !cp.approach.allFinite() || !cp.retreat.allFinite() ||
        !cp.frame.rotation.allFinite())
      return tl::unexpected(Error{ErrorCode::non_finite, field, field + " has a non-finite coordinate"});
    if (cp.u.norm() <= 1e-9)
      return tl::unexpected(Error{ErrorCode::invalid_options, field + ".u", field + " has a zero approach vector"});
    TranslatedControlPoint t;
    t.cad = cp.weld;
    t.registered = T * cp.weld;
    t.u = (T.linear() * cp.u).normalized();
    t.orientation = geom::canonical_sign(Eigen::Quaterniond(T.linear() * cp.frame.rotation).normalized());
    LineHit hit = scan.intersect_line(t.registered, t.u, options.search_mm, options.probe);
    // Where the CAD has a corner here (a seam of two faces), both faces moved onto their scan
    // points fix the seam with their orientation known (the registered CAD's): one offset a face
    // to fit from the points, not a plane's three. Taken where the scan's points fixed no plane;
    // where they fixed one plane whose crossing lies farther than kPlaneAgreesMm from that seam
    // (the plane is a neighbouring face's: a stripe on the web, crossed millimetres before the
    // fillet); and where the scan's own plane or seam agrees with it within kPlaneAgreesMm and
    // is the noisier (sparse noisy stripes: a few points fit a plane's tilt poorly). Where the
    // two disagree and the scan's own fit is kept, their distance is part of its uncertainty.
    if (faces_at) {
      const std::vector<ModelFace> faces = faces_at(k);
      if (!hit.hit || faces.size() == 2) {
        LineHit on_faces = scan.intersect_line_on_faces(t.registered, t.u, options.search_mm, faces);
        const bool agree = hit.hit && on_faces.hit && (on_faces.point - hit.point).norm() <= kPlaneAgreesMm;
        const bool take = on_faces.hit && (!hit.hit || (on_faces.seam && !hit.seam && !agree) ||
                                           (on_faces.seam && agree && on_faces.covariance.trace() < hit.covariance.trace()));
        if (take) {
          hit = std::move(on_faces), t.on_model_faces = true;
        } else if (hit.hit && on_faces.hit && !agree) {
          // Two fits of the same points, millimetres apart: the scan does not say where the
          // point is within that (a stripe dipping into a butt joint's gap tilted the plane).
          const geom::Vec3 apart = on_faces.point - hit.point;
          hit.covariance += apart * apart.transpose();
        }
      }
    }
    if (hit.hit && !hit.seam && !t.on_model_faces) {
      const double past = past_points_mm(scan, hit.point, hit.normal, T.linear() * cp.q);
      if (past > kPastPointsMm) {
        char why[200];
        std::snprintf(why, sizeof why,
                      "the line crosses the scanned face %.2f mm past its points across the seam: no edge of the face "
                      "is measured there (a gap or an edge where the CAD has none, or a shadow)", past);
        hit.hit = false, hit.miss = why;
      }
    }
    t.missed = !hit.hit;
    t.miss_reason = hit.miss;
    t.on_seam = hit.seam;
    t.lateral_mm = hit.lateral_mm;
    t.translated = hit.hit ? hit.point : t.registered;
    t.offset_mm = hit.hit ? hit.t : 0;
    t.deviation_mm = (t.translated - t.registered).norm();
    t.surface_normal = hit.normal;
    t.covariance = hit.covariance;
    t.registered_normal = hit.registered_normal, t.registered_gain = hit.registered_gain;
    const geom::Vec3 shift = t.translated - t.registered;
    t.approach = T * cp.approach + shift;
    t.retreat = T * cp.retreat + shift;
    out.push_back(t);
  }
  return out;
}

}  // namespace seampath::registration
