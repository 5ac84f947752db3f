#include "request_codec.hpp"

#include "seampath/geometry_json/json_codec.hpp"

// The settings' plain groups under their JSON names (export-request.schema.json checks the ranges
// first); a member left out keeps the core's default. Poses, points and axes need their codecs
// and pointers, so decode_settings reads those by hand.
namespace seampath::programs {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Speeds, approach, weld, retreat)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Blending, weld_mm, transit_mm, weld_cnt, transit_cnt)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Process, seam_data, weld_data, arc_schedule)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(FanucFrames, user_frame, user_tool)
}  // namespace seampath::programs

namespace seampath::export_api {
namespace {

using json::FieldError;
using nlohmann::json;

// Fills `pose` from j[key] when present; the pointer of an error is base/key/….
tl::expected<void, FieldError> optional_pose(const json& j, const char* key, const std::string& base, geom::Pose& pose) {
  if (!j.contains(key)) return {};
  auto p = geom::decode_pose(j[key], base + "/" + key);
  if (!p) return tl::unexpected(p.error());
  pose = *p;
  return {};
}

tl::expected<void, FieldError> decode_settings(const json& s, programs::Settings& out) {
  out.program = s.value("program", out.program);
  out.module = s.value("module", out.module);
  if (s.contains("tool")) {
    const json& t = s["tool"];
    out.tool.name = t.value("name", out.tool.name);
    if (auto r = optional_pose(t, "tcp", "/settings/tool", out.tool.tcp); !r) return r;
    out.tool.mass_kg = t.value("mass_kg", out.tool.mass_kg);
    if (t.contains("cog_mm")) {
      auto c = geom::decode_point(t["cog_mm"], "/settings/tool/cog_mm");
      if (!c) return tl::unexpected(c.error());
      out.tool.cog_mm = *c;
    }
  }
  if (s.contains("work_object")) {
    const json& w = s["work_object"];
    out.work_object.name = w.value("name", out.work_object.name);
    if (auto r = optional_pose(w, "frame", "/settings/work_object", out.work_object.frame); !r) return r;
  }
  out.speeds = s.value("speeds_mm_s", out.speeds);
  out.joint_speed_percent = s.value("joint_speed_percent", out.joint_speed_percent);
  out.blending = s.value("blending", out.blending);
  if (s.contains("process") && s["process"]["arc"].get<bool>()) out.process = s["process"].get<programs::Process>();
  if (s.contains("tool_axes")) {  // the schema allows only the six signed axes
    const json& a = s["tool_axes"];
    if (a.contains("x")) out.tool_axes.x = *programs::parse_axis(a["x"].get<std::string>());
    if (a.contains("z")) out.tool_axes.z = *programs::parse_axis(a["z"].get<std::string>());
  }
  out.fanuc = s.value("fanuc", out.fanuc);
  return {};
}

}  // namespace

tl::expected<programs::ExportRequest, FieldError> decode_request(const json& body) {
  programs::ExportRequest r;
  const json& points = body["path"];
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string at = "/path/" + std::to_string(k);
    programs::ControlPoint c;
    for (auto [key, pose] : {std::pair{"approach", &c.approach}, {"weld", &c.weld}, {"retreat", &c.retreat}}) {
      auto p = geom::decode_pose(points[k][key], at + "/" + key);
      if (!p) return tl::unexpected(p.error());
      *pose = *p;
    }
    r.control_points.push_back(c);
  }
  for (const json& f : body["formats"]) r.formats.push_back(*programs::parse_format(f.get<std::string>()));  // schema enum
  if (body.contains("settings"))
    if (auto s = decode_settings(body["settings"], r.settings); !s) return tl::unexpected(s.error());
  return r;
}

}  // namespace seampath::export_api
