#include "seampath/orchestrator/job_view.hpp"

#include <cmath>

#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::orchestrator {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int kViewPixels = 1024;

nlohmann::json camera(const Isometry3d& T_base_cam, double f, double cx, double cy, int width, int height) {
  return {{"pose", geom::encode_pose(T_base_cam)}, {"fx", f}, {"fy", f}, {"cx", cx},
          {"cy", cy}, {"width", width}, {"height", height}};
}

tl::expected<nlohmann::json, std::string> scanner_view(const nlohmann::json& scan) {
  auto robot = geom::decode_pose_isometry(scan["robot_pose"]);
  auto hand_eye = geom::decode_pose_isometry(scan["hand_eye"]);
  if (!robot) return tl::make_unexpected("robot_pose: " + robot.error().message);
  if (!hand_eye) return tl::make_unexpected("hand_eye: " + hand_eye.error().message);
  const auto& c = scan["calibration"];
  const double Dp = c["Dp"].get<double>(), Ds = c["Ds"].get<double>(), P = c["P"].get<double>();
  const Isometry3d T_base_S = *robot * *hand_eye;
  Matrix3d R_S_cam;  // columns: camera x (right), y (down), z (forward) in S
  R_S_cam.col(0) = Vector3d::UnitY();
  R_S_cam.col(1) = -Vector3d::UnitZ();
  R_S_cam.col(2) = -Vector3d::UnitX();
  Isometry3d T_S_cam = Isometry3d::Identity();
  T_S_cam.linear() = R_S_cam;
  T_S_cam.translation() = Vector3d(Dp, 0, Ds);
  nlohmann::json perspective = camera(T_base_S * T_S_cam, 1.0 / P, c["h0"].get<double>(), c["v0"].get<double>(),
                                      c["width"].get<int>(), c["height"].get<int>());
  // The scanner measures nothing outside its depth range d = Dp − x_S, which is the camera's z.
  perspective["near_mm"] = c["depth_range_mm"][0];
  perspective["far_mm"] = c["depth_range_mm"][1];
  return nlohmann::json{{"view", {{"perspective", std::move(perspective)}}},
                        {"second_centre", geom::encode_point(T_base_S * Vector3d(Dp, 0, 0))}};
}

tl::expected<nlohmann::json, std::string> look_at(const nlohmann::json& view) {
  auto eye = geom::decode_point(view["eye"]);
  auto target = geom::decode_point(view["target"]);
  if (!eye || !target) return tl::make_unexpected(std::string("view: eye and target must be points"));
  const Vector3d z = (*target - *eye);
  if (z.norm() < 1e-9) return tl::make_unexpected(std::string("view: eye and target coincide"));
  Vector3d up = Vector3d::UnitZ();
  if (view.contains("up")) {
    if (auto u = geom::decode_point(view["up"]); u && u->norm() > 1e-9) up = *u;
  }
  Vector3d zn = z.normalized();
  if (std::abs(zn.dot(up.normalized())) > 0.999) up = std::abs(zn.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d y = -(up - up.dot(zn) * zn).normalized();  // image rows run down, against `up`
  const Vector3d x = y.cross(zn);
  Isometry3d T = Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = zn;
  T.translation() = *eye;
  const double f = 0.5 * kViewPixels / std::tan(30.0 * M_PI / 180.0);
  return nlohmann::json{{"view", {{"perspective", camera(T, f, 0.5 * (kViewPixels - 1), 0.5 * (kViewPixels - 1),
                                                         kViewPixels, kViewPixels)}}}};
}

}  // namespace

nlohmann::json visibility_points(const nlohmann::json& control_points) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& cp : control_points) points.push_back({{"weld", cp.at("p2")}, {"approach", cp.at("p1")}});
  return points;
}

tl::expected<nlohmann::json, std::string> visible_request(const nlohmann::json& job) {
  tl::expected<nlohmann::json, std::string> body = tl::make_unexpected(std::string("no view"));
  if (job.contains("view")) {
    body = look_at(job["view"]);
  } else {  // every image scan's scanner: the first as the view, the others as more_views
    nlohmann::json more = nlohmann::json::array();
    for (const auto& scan : job.value("scans", nlohmann::json::array())) {
      if (!scan.contains("image")) continue;
      auto view = scanner_view(scan);
      if (!view) return view;
      if (body) {
        more.push_back(std::move(*view));
      } else {
        body = std::move(view);
      }
    }
    if (body && !more.empty()) (*body)["more_views"] = std::move(more);
    // No incidence limit: a face the scanner sees at grazing incidence (a web from above, a
    // plate's edge face) still holds stripe points, and it is often the one face that fixes the
    // part across the seam (decisions.md, "The visible CAD surface").
  }
  if (!body) return body;
  if (job.contains("visible")) {  // sampling options pass through
    for (const auto& [key, value] : job["visible"].items()) (*body)[key] = value;
  }
  return body;
}

}  // namespace seampath::orchestrator
