#pragma once
// Where the visible CAD surface is seen from (paper §5; issue 7: "default visibility view: the
// first scan's camera pose"). For an image scan the scanner's camera (DESIGN.md §4: centre
// (Dp, 0, Ds) in the scanner frame S, looking along −x_S, image rows along −z_S, columns along
// +y_S, so f/pixel = 1/P and the principal point is (h0, v0)) is placed in the base frame by
// robot_pose · hand_eye; the projector centre (Dp, 0, 0) is the second centre, since a stripe
// needs both to see the point. A request's `view` {eye, target, up?} gives a pinhole camera
// with a 60° field of view instead.
#include <string>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

namespace seampath::orchestrator {

// The body of the cad service's POST /v1/meshes/{id}/visible for this job.
tl::expected<nlohmann::json, std::string> visible_request(const nlohmann::json& job_request);

}  // namespace seampath::orchestrator
