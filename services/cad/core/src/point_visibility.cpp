// Per-control-point visibility (point_visibility.hpp): exact ray tests per view at a probe off
// the weld point, the furthest state over the views.
#include "seampath/cad/point_visibility.hpp"

#include <algorithm>
#include <limits>

#include "visible_parallel.hpp"
#include "visible_view.hpp"

namespace seampath::cad {

namespace {

using detail::Placement;
using detail::ResolvedView;
using geom::Vec3;

// The probe lies in free air, not on a face, so a segment to it only needs to stop a hair short
// (1e-6 of its length) to keep float rounding at the probe from counting as a hit.
constexpr double kSegmentEnd = 1 - 1e-6;
constexpr std::size_t kPointsPerTile = 64;

bool blocked(const raycast::RayScene& scene, const Vec3& from, const Vec3& q) {
  return scene.occluded(raycast::Ray{from, q - from}, 0, kSegmentEnd);
}

PointState state_in(const raycast::RayScene& scene, const ResolvedView& rv, const Vec3& q) {
  const detail::ViewGeometry& view = rv.geometry;
  switch (detail::placement(view, q)) {
    case Placement::outside_image: return PointState::outside_view;
    case Placement::outside_range: return PointState::out_of_range;
    case Placement::inside: break;
  }
  if (view.perspective ? blocked(scene, view.origin, q)
                       : scene.occluded(raycast::Ray{q, -view.direction()}, 0, std::numeric_limits<double>::infinity()))
    return PointState::occluded;
  if (rv.second && blocked(scene, *rv.second, q)) return PointState::shadowed;
  return PointState::visible;
}

tl::unexpected<VisibilityError> invalid_point(std::size_t i, const char* what) {
  VisibilityError e{VisibilityErrorCode::invalid_point, what};
  e.point = i;
  return tl::unexpected(e);
}

}  // namespace

std::string_view to_string(PointState state) {
  switch (state) {
    case PointState::outside_view: return "outside_view";
    case PointState::out_of_range: return "out_of_range";
    case PointState::occluded: return "occluded";
    case PointState::shadowed: return "shadowed";
    case PointState::visible: return "visible";
  }
  return "unknown";
}

tl::expected<std::vector<PointState>, VisibilityError> point_visibility(const raycast::RayScene& scene,
                                                                         const VisibilityOptions& options,
                                                                         std::span<const ControlPointSight> points) {
  const auto views = detail::resolve_views(options, scene.bounds());
  if (!views) return tl::unexpected(views.error());
  std::vector<Vec3> probes(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.weld.allFinite() || !p.approach.allFinite()) return invalid_point(i, "weld and approach must be finite");
    const Vec3 towards = p.approach - p.weld;
    if (!(towards.norm() > 0)) return invalid_point(i, "the approach point equals the weld point");
    probes[i] = p.weld + kProbeOffsetMm * towards.normalized();
  }
  std::vector<PointState> out(points.size(), PointState::outside_view);
  detail::parallel_tiles(points.size(), kPointsPerTile, options.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      for (const auto& rv : *views) {  // the first view to reach a state keeps it (ties: the first view)
        out[i] = std::max(out[i], state_in(scene, rv, probes[i]));
        if (out[i] == PointState::visible) break;
      }
  });
  return out;
}

}  // namespace seampath::cad
