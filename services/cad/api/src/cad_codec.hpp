#pragma once
// JSON ↔ cad core types for the cad routes (schemas have checked the shapes already; this checks
// what a schema cannot: finiteness, unit quaternions, non-zero directions).
#include <vector>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/cad/picking.hpp"
#include "seampath/cad/point_visibility.hpp"
#include "seampath/path/tool_frames.hpp"
#include "seampath/cad/visible_surface.hpp"
#include "seampath/http/message.hpp"

namespace seampath::cad_api {

// rays: [{"origin","direction"} | {"pixel","camera"}] at JSON pointer `base` ("/rays").
tl::expected<std::vector<raycast::Ray>, http::Response> decode_rays(const nlohmann::json& rays, const std::string& base);
// Binary pick rays: little-endian float64 ox oy oz dx dy dz per ray (48 bytes), at most `max_rays`.
inline constexpr std::string_view kBinaryRaysMediaType = "application/vnd.seampath.rays";
inline constexpr std::size_t kMaxPickRays = 100'000;
tl::expected<std::vector<raycast::Ray>, http::Response> decode_binary_rays(std::string_view bytes, std::size_t max_rays);
tl::expected<cad::PinholeCamera, http::Response> decode_camera(const nlohmann::json& j, const std::string& base);
// view: {"perspective"} | {"orthographic"} at JSON pointer `base` ("/view", "/more_views/2/view").
tl::expected<cad::View, http::Response> decode_view(const nlohmann::json& view, const std::string& base);
tl::expected<cad::VisibilityOptions, http::Response> decode_visibility(const nlohmann::json& body);
// points: [{"weld", "approach"}] at `base` ("/points"); an approach equal to its weld is refused there.
tl::expected<std::vector<cad::ControlPointSight>, http::Response> decode_sights(const nlohmann::json& points,
                                                                               const std::string& base);

// {"hits":[…]} written directly as text: for 100,000 rays a JSON DOM costs more than the picking.
std::string encode_picks(const std::vector<cad::Pick>& picks);
nlohmann::json encode_control_point(std::size_t index, const path::ControlPointInput& input,
                                    const path::ControlPointFrames& frames);

}  // namespace seampath::cad_api
