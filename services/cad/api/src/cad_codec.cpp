#include "cad_codec.hpp"

#include <cmath>
#include <algorithm>
#include <bit>
#include <cstring>
#include <numbers>

#include <fmt/format.h>

#include "cad_problems.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::cad_api {
namespace {

http::Response codec_problem(const geom::FieldError& e) { return field_problem(e.pointer, e.message); }

nlohmann::json encode_tool_pose(const geom::Vec3& position, const path::ToolFrame& f) {
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) matrix.push_back({f.rotation(r, 0), f.rotation(r, 1), f.rotation(r, 2)});
  constexpr double deg = 180.0 / std::numbers::pi;
  return {{"position", geom::encode_point(position)},
          {"quaternion", geom::encode_quaternion(f.quaternion)},
          {"matrix", std::move(matrix)},
          {"angles_deg", {{"theta", f.angles.theta * deg}, {"phi", f.angles.phi * deg}, {"beta", f.angles.beta * deg}}}};
}

}  // namespace

tl::expected<cad::PinholeCamera, http::Response> decode_camera(const nlohmann::json& j, const std::string& base) {
  auto pose = geom::decode_pose(j.at("pose"), base + "/pose");
  if (!pose) return tl::make_unexpected(codec_problem(pose.error()));
  cad::PinholeCamera camera;
  camera.pose = *pose;
  camera.fx = j.at("fx").get<double>();
  camera.fy = j.at("fy").get<double>();
  camera.cx = j.at("cx").get<double>();
  camera.cy = j.at("cy").get<double>();
  return camera;
}

tl::expected<std::vector<raycast::Ray>, http::Response> decode_binary_rays(std::string_view bytes, std::size_t max_rays) {
  constexpr std::size_t kRayBytes = 6 * sizeof(double);
  static_assert(std::endian::native == std::endian::little, "binary rays are little-endian");
  if (bytes.empty() || bytes.size() % kRayBytes != 0) {
    return tl::make_unexpected(http::problem_response(
        400, fmt::format("A binary ray body holds 48 bytes per ray; got {} bytes.", bytes.size())));
  }
  const std::size_t n = bytes.size() / kRayBytes;
  if (n > max_rays) return tl::make_unexpected(http::problem_response(413, fmt::format("{} rays exceed the limit of {}.", n, max_rays)));
  std::vector<raycast::Ray> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    double v[6];
    std::memcpy(v, bytes.data() + i * kRayBytes, kRayBytes);
    if (!std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); })) {
      return tl::make_unexpected(field_problem("/rays/" + std::to_string(i), "the ray has a non-finite coordinate"));
    }
    out[i] = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    if (!(out[i].direction.norm() > 1e-12)) {
      return tl::make_unexpected(field_problem("/rays/" + std::to_string(i) + "/direction", "the ray direction has zero length"));
    }
  }
  return out;
}

tl::expected<std::vector<raycast::Ray>, http::Response> decode_rays(const nlohmann::json& rays, const std::string& base) {
  std::vector<raycast::Ray> out;
  out.reserve(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto& r = rays[i];
    const std::string at = base + "/" + std::to_string(i);
    if (r.contains("pixel")) {
      auto camera = decode_camera(r.at("camera"), at + "/camera");
      if (!camera) return tl::make_unexpected(camera.error());
      out.push_back(cad::unproject(*camera, r["pixel"][0].get<double>(), r["pixel"][1].get<double>()));
      continue;
    }
    auto origin = geom::decode_point(r.at("origin"), at + "/origin");
    if (!origin) return tl::make_unexpected(codec_problem(origin.error()));
    auto direction = geom::decode_point(r.at("direction"), at + "/direction");
    if (!direction) return tl::make_unexpected(codec_problem(direction.error()));
    if (!(direction->norm() > 1e-12)) return tl::make_unexpected(field_problem(at + "/direction", "the ray direction has zero length"));
    out.push_back({*origin, *direction});
  }
  return out;
}

tl::expected<cad::View, http::Response> decode_view(const nlohmann::json& view, const std::string& base) {
  if (view.contains("perspective")) {
    const auto& p = view["perspective"];
    auto camera = decode_camera(p, base + "/perspective");
    if (!camera) return tl::make_unexpected(camera.error());
    if (!p.contains("width") || !p.contains("height")) {
      return tl::make_unexpected(field_problem(base + "/perspective", "a perspective view needs width and height"));
    }
    cad::PerspectiveView v;
    v.pose = camera->pose;
    v.fx = camera->fx, v.fy = camera->fy, v.cx = camera->cx, v.cy = camera->cy;
    v.width = p["width"].get<int>();
    v.height = p["height"].get<int>();
    v.near_mm = p.value("near_mm", v.near_mm);
    v.far_mm = p.value("far_mm", v.far_mm);
    if (!(v.near_mm < v.far_mm)) return tl::make_unexpected(field_problem(base + "/perspective/far_mm", "far_mm must exceed near_mm"));
    return v;
  }
  const auto& o = view.at("orthographic");
  auto direction = geom::decode_point(o.at("direction"), base + "/orthographic/direction");
  if (!direction) return tl::make_unexpected(codec_problem(direction.error()));
  if (!(direction->norm() > 1e-12)) {
    return tl::make_unexpected(field_problem(base + "/orthographic/direction", "the view direction has zero length"));
  }
  cad::OrthographicView v;
  v.direction = direction->normalized();
  v.width = o.value("width", v.width);
  v.height = o.value("height", v.height);
  return v;
}

tl::expected<cad::VisibilityOptions, http::Response> decode_visibility(const nlohmann::json& body) {
  cad::VisibilityOptions options;
  auto view = decode_view(body.at("view"), "/view");
  if (!view) return tl::make_unexpected(view.error());
  options.view = *view;
  if (body.contains("second_centre")) {
    auto centre = geom::decode_point(body["second_centre"], "/second_centre");
    if (!centre) return tl::make_unexpected(codec_problem(centre.error()));
    options.second_centre = *centre;
  }
  const auto more = body.value("more_views", nlohmann::json::array());  // schema: at most 63
  for (std::size_t i = 0; i < more.size(); ++i) {
    const std::string at = "/more_views/" + std::to_string(i);
    auto v = decode_view(more[i].at("view"), at + "/view");
    if (!v) return tl::make_unexpected(v.error());
    std::optional<geom::Vec3> second;
    if (more[i].contains("second_centre")) {
      auto centre = geom::decode_point(more[i]["second_centre"], at + "/second_centre");
      if (!centre) return tl::make_unexpected(codec_problem(centre.error()));
      second = *centre;
    }
    options.more_views.emplace_back().view = *v;
    options.more_views.back().second_centre = second;
  }
  options.density_per_mm2 = body.value("density_per_mm2", options.density_per_mm2);
  options.max_incidence_deg = body.value("max_incidence_deg", options.max_incidence_deg);  // schema: 0–90
  options.max_points = body.value("max_points", options.max_points);
  options.seed = body.value("seed", options.seed);
  options.want_depth_image = body.value("depth_image", false);
  return options;
}

tl::expected<std::vector<cad::ControlPointSight>, http::Response> decode_sights(const nlohmann::json& points,
                                                                               const std::string& base) {
  std::vector<cad::ControlPointSight> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = base + "/" + std::to_string(i);
    auto weld = geom::decode_point(points[i].at("weld"), at + "/weld");
    if (!weld) return tl::make_unexpected(codec_problem(weld.error()));
    auto approach = geom::decode_point(points[i].at("approach"), at + "/approach");
    if (!approach) return tl::make_unexpected(codec_problem(approach.error()));
    if (*approach == *weld) return tl::make_unexpected(field_problem(at + "/approach", "the approach point equals the weld point"));
    out.push_back({*weld, *approach});
  }
  return out;
}

std::string encode_picks(const std::vector<cad::Pick>& picks) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{{\"hits\":[");
  // fmt prints doubles in their shortest round-trip form, as nlohmann does.
  auto point = [&out](const geom::Vec3& p) { fmt::format_to(std::back_inserter(out), "[{},{},{}]", p.x(), p.y(), p.z()); };
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const cad::Pick& p = picks[i];
    if (i) out.push_back(',');
    if (!p.hit) {
      fmt::format_to(std::back_inserter(out), "{{\"hit\":false}}");
      continue;
    }
    fmt::format_to(std::back_inserter(out), "{{\"hit\":true,\"p1\":");
    point(p.p1);
    fmt::format_to(std::back_inserter(out), ",\"p2\":");
    point(p.p2);
    fmt::format_to(std::back_inserter(out), ",\"triangle\":{},\"barycentric\":[{},{}],\"distance\":{},\"normal\":", p.triangle,
                   p.u, p.v, p.distance);
    point(p.normal);
    out.push_back('}');
  }
  fmt::format_to(std::back_inserter(out), "]}}");
  return fmt::to_string(out);
}

nlohmann::json encode_control_point(std::size_t index, const path::ControlPointInput& input,
                                    const path::ControlPointFrames& f) {
  return {{"index", index},
          {"p1", geom::encode_point(input.p1)},
          {"p2", geom::encode_point(input.p2)},
          {"u", geom::encode_point(f.u)},
          {"q", geom::encode_point(f.q)},
          {"approach", encode_tool_pose(f.approach, f.frame)},
          {"weld", encode_tool_pose(f.weld, f.frame)},
          {"retreat", encode_tool_pose(f.retreat, f.frame)}};
}

}  // namespace seampath::cad_api
