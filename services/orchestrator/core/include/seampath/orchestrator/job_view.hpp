#pragma once
// Where the visible CAD surface is seen from (paper §5; issue 7: "default visibility view: the
// first scan's camera pose"). For an image scan the scanner's camera (DESIGN.md §4: centre
// (Dp, 0, Ds) in the scanner frame S, looking along −x_S, image rows along −z_S, columns along
// +y_S, so f/pixel = 1/P and the principal point is (h0, v0)) is placed in the base frame by
// robot_pose · hand_eye; the projector centre (Dp, 0, 0) is the second centre, since a stripe
// needs both to see the point; the camera's depth range [near_mm, far_mm] is the calibration's
// depth_range_mm (d = Dp − x_S is the camera's z), since the scanner measures nothing outside it.
// Every image scan adds its scanner (issue 15: the visible surface is the union of what the
// scans see): the first is `view` + `second_centre`, the others `more_views` in scan order.
// A request's `view` {eye, target, up?} gives a pinhole camera with a 60° field of view instead.
#include <string>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

namespace seampath::orchestrator {

// The body of the cad service's POST /v1/meshes/{id}/visible for this job.
tl::expected<nlohmann::json, std::string> visible_request(const nlohmann::json& job_request);

// The `points` of that request from cad's /path control_points: [{"weld": p2, "approach": p1}],
// so cad reports whether the scan can see each control point (and why not).
nlohmann::json visibility_points(const nlohmann::json& control_points);

}  // namespace seampath::orchestrator
