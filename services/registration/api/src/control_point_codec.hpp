#pragma once
// Control points of POST /v1/verify (registration-control-point.schema.json): an element of the
// cad service's /path response passed through unchanged, or the minimal {p2, u, approach,
// retreat, orientation}. Both become path::ControlPointFrames, what the core translates.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/path/tool_frames.hpp"
#include "seampath/http/message.hpp"

namespace seampath::registration_api {

// `list` at JSON pointer `base` ("/control_points"); a non-unit quaternion is a 422 naming it.
tl::expected<std::vector<path::ControlPointFrames>, http::Response> decode_control_points(const nlohmann::json& list,
                                                                                          const std::string& base);

}  // namespace seampath::registration_api
