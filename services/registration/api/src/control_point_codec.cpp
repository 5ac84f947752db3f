#include "control_point_codec.hpp"

#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::registration_api {
namespace {

using Decoded = tl::expected<path::ControlPointFrames, geom::FieldError>;

path::ToolFrame frame_of(const Eigen::Quaterniond& q) {
  path::ToolFrame f;
  f.rotation = q.toRotationMatrix();
  f.quaternion = geom::canonical_sign(q);
  f.angles = path::angles_from_rotation(f.rotation);
  return f;
}

// The members the two forms share, at their JSON pointers inside the element.
struct Members {
  const char* approach;
  const char* retreat;
  const char* orientation;
};
constexpr Members kPathElement{"/approach/position", "/retreat/position", "/weld/quaternion"};
constexpr Members kMinimal{"/approach", "/retreat", "/orientation"};

Decoded decode_element(const nlohmann::json& j, const std::string& at, const Members& m) {
  auto point = [&](const std::string& member) { return geom::decode_point(j.at(nlohmann::json::json_pointer(member)), at + member); };
  path::ControlPointFrames f;
  auto p2 = point("/p2");
  if (!p2) return tl::unexpected(p2.error());
  auto u = point("/u");
  if (!u) return tl::unexpected(u.error());
  auto approach = point(m.approach);
  if (!approach) return tl::unexpected(approach.error());
  auto retreat = point(m.retreat);
  if (!retreat) return tl::unexpected(retreat.error());
  auto q = geom::decode_quaternion(j.at(nlohmann::json::json_pointer(m.orientation)), at + m.orientation);
  if (!q) return tl::unexpected(q.error());
  f.weld = *p2, f.u = *u, f.approach = *approach, f.retreat = *retreat;
  f.frame = frame_of(*q);
  f.q = f.frame.rotation.col(1);  // the frame's y; q served only to build it
  if (j.contains("q")) {
    auto q_given = point("/q");
    if (!q_given) return tl::unexpected(q_given.error());
    f.q = *q_given;
  }
  return f;
}

}  // namespace

tl::expected<std::vector<path::ControlPointFrames>, http::Response> decode_control_points(const nlohmann::json& list,
                                                                                          const std::string& base) {
  std::vector<path::ControlPointFrames> out;
  out.reserve(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = base + "/" + std::to_string(k);
    // The schema admits exactly one of the forms; only the path element has "weld".
    auto cp = decode_element(list[k], at, list[k].contains("weld") ? kPathElement : kMinimal);
    if (!cp) return tl::unexpected(http::field_problem(cp.error().pointer, cp.error().message));
    out.push_back(std::move(*cp));
  }
  return out;
}

}  // namespace seampath::registration_api
