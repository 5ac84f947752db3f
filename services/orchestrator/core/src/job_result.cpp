#include "seampath/orchestrator/job_result.hpp"

#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::orchestrator {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

tl::expected<Vector3d, std::string> point(const nlohmann::json& j, const std::string& what) {
  auto p = geom::decode_point(j);
  if (!p) return tl::make_unexpected(what + ": " + p.error().message);
  return *p;
}

// A tool pose of the cad path response (position + quaternion) as a transform.
tl::expected<Isometry3d, std::string> frame(const nlohmann::json& pose, const std::string& what) {
  if (!pose.is_object()) return tl::make_unexpected(what + " missing");
  auto T = geom::decode_pose_isometry({{"position", pose.value("position", nlohmann::json())},
                                       {"quaternion", pose.value("quaternion", nlohmann::json())}});
  if (!T) return tl::make_unexpected(what + ": " + T.error().message);
  return *T;
}

}  // namespace

tl::expected<std::vector<VerifiedPoint>, std::string> verified_path(const nlohmann::json& request,
                                                                    const StepOutputs& outputs) {
  auto path = outputs.find("path");
  if (path == outputs.end()) return tl::make_unexpected(std::string("no path output"));
  const nlohmann::json& cps = path->second.value("control_points", nlohmann::json::array());
  const bool online = is_online(request);
  nlohmann::json verify = nlohmann::json::object();
  Isometry3d T = Isometry3d::Identity();
  if (!online) {
    auto v = outputs.find("verify");
    if (v == outputs.end()) return tl::make_unexpected(std::string("no verify output"));
    verify = v->second;
    auto t = geom::decode_transform(verify.value("transform", nlohmann::json()));
    if (!t) return tl::make_unexpected("verify transform: " + t.error().message);
    T = *t;
  }
  const nlohmann::json& vcps = verify.value("control_points", nlohmann::json::array());
  std::vector<VerifiedPoint> out;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const std::string at = "control point " + std::to_string(i);
    auto p2 = point(cps[i].value("p2", nlohmann::json()), at + " p2");
    auto weld = frame(cps[i].value("weld", nlohmann::json()), at + " weld");
    auto approach = frame(cps[i].value("approach", nlohmann::json()), at + " approach");
    auto retreat = frame(cps[i].value("retreat", nlohmann::json()), at + " retreat");
    if (!p2) return tl::make_unexpected(p2.error());
    if (!weld) return tl::make_unexpected(weld.error());
    if (!approach) return tl::make_unexpected(approach.error());
    if (!retreat) return tl::make_unexpected(retreat.error());
    Vector3d registered = T * *p2, translated = registered;
    double deviation = 0;
    if (!online) {
      if (i >= vcps.size()) return tl::make_unexpected(at + ": not in the verify output");
      if (vcps[i].contains("registered")) {
        auto r = point(vcps[i]["registered"], at + " registered");
        if (!r) return tl::make_unexpected(r.error());
        registered = *r;
      }
      translated = registered;
      if (vcps[i].contains("translated") && !vcps[i]["translated"].is_null()) {
        auto t = point(vcps[i]["translated"], at + " translated");
        if (!t) return tl::make_unexpected(t.error());
        translated = *t;
      }
      deviation = vcps[i].value("deviation_mm", (translated - registered).norm());
    }
    const Vector3d shift = translated - registered;
    auto moved = [&](const Isometry3d& cad_frame) {
      Isometry3d f = T * cad_frame;
      f.translation() += shift;
      return geom::encode_pose(f);
    };
    VerifiedPoint vp;
    vp.cad = geom::encode_point(*p2);
    vp.registered = geom::encode_point(registered);
    vp.translated = geom::encode_point(translated);
    vp.deviation_mm = deviation;
    vp.approach = moved(*approach);
    vp.weld = moved(*weld);
    vp.weld["position"] = vp.translated;
    vp.retreat = moved(*retreat);
    out.push_back(std::move(vp));
  }
  return out;
}

tl::expected<nlohmann::json, std::string> assemble_result(const nlohmann::json& request,
                                                          const StepOutputs& outputs) {
  auto path = verified_path(request, outputs);
  if (!path) return tl::make_unexpected(path.error());
  nlohmann::json result = {{"mode", is_online(request) ? "online" : "cad"}};
  if (auto v = outputs.find("verify"); v != outputs.end()) {
    for (const char* key : {"verdict", "global_rmse_mm", "local_rmse_mm", "transform", "reasons"}) {
      if (v->second.contains(key)) result[key] = v->second[key];
    }
  } else {
    result["verdict"] = "proceed";  // online: the path lies on the scan itself, nothing to verify
  }
  nlohmann::json cps = nlohmann::json::array();
  for (const auto& p : *path) {
    cps.push_back({{"cad", p.cad},
                   {"registered", p.registered},
                   {"translated", p.translated},
                   {"deviation_mm", p.deviation_mm},
                   {"approach", p.approach["position"]},
                   {"orientation", p.weld["quaternion"]}});
  }
  result["control_points"] = std::move(cps);
  nlohmann::json programs = nlohmann::json::object();
  if (auto e = outputs.find("export"); e != outputs.end() && e->second.is_object()) {
    programs = e->second.value("programs", nlohmann::json::object());
  }
  result["programs"] = std::move(programs);
  return result;
}

}  // namespace seampath::orchestrator
