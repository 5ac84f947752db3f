#pragma once
// Issue 15: whether the scan can measure a control point at all, and if not, why, so that a point
// the verify step cannot find is reported with its cause instead of a guess.
//
// Each point is tested against every view of VisibilityOptions (`view`, then `more_views`) at a
// probe kProbeOffsetMm from the weld point towards its approach point: the weld point itself
// lies on two faces at a fillet corner, where rays to it would graze them, while the probe lies
// in the free air on the side the point is welded (and scanned) from. Per view the tests run in
// this order, and the first that fails names the state:
//   outside_view  the probe is not in the image (or not in front of the camera);
//   out_of_range  its depth along the camera axis lies outside [near_mm, far_mm];
//   occluded      the segment from the camera centre to it is blocked (orthographic: the ray
//                 from it against the viewing direction);
//   shadowed      the segment from the second centre (the projector) to it is blocked;
//   visible       none failed.
// A point is visible if any view sees it; otherwise its state is that of the view that got
// furthest in the order above (on a tie the first such view; the state is the same).
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/cad/visible_surface.hpp"

namespace seampath::cad {

// Ordered by how far the tests got: a larger value is nearer to being seen.
enum class PointState : std::uint8_t { outside_view, out_of_range, occluded, shadowed, visible };
std::string_view to_string(PointState state);

struct ControlPointSight {
  geom::Vec3 weld;      // p2, base frame, mm
  geom::Vec3 approach;  // p1: gives the side the point is seen from
};

inline constexpr double kProbeOffsetMm = 0.5;

// One state per point, in order. The views are validated as sample_visible_surface does
// (invalid_view, invalid_options with the view's index); a non-finite point or an approach point
// equal to its weld point is invalid_point with the point's index. `threads` as in the options.
tl::expected<std::vector<PointState>, VisibilityError> point_visibility(const raycast::RayScene& scene,
                                                                         const VisibilityOptions& options,
                                                                         std::span<const ControlPointSight> points);

}  // namespace seampath::cad
