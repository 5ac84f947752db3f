#include "request_inputs.hpp"

#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::registration_api {
namespace {

using registration::IcpMethod;
using registration::RobustKernel;

IcpMethod method_of(const std::string& name) {  // the schema allows these three
  if (name == "point_to_point") return IcpMethod::point_to_point;
  if (name == "symmetric") return IcpMethod::symmetric;
  return IcpMethod::point_to_plane;
}

RobustKernel kernel_of(const std::string& name) {
  if (name == "none") return RobustKernel::none;
  if (name == "tukey") return RobustKernel::tukey;
  return RobustKernel::huber;
}

registration::IcpOptions icp_options(const nlohmann::json& body) {  // ranges checked by the schema
  registration::IcpOptions o;
  o.method = method_of(body.value("method", "point_to_plane"));
  const nlohmann::json j = body.value("options", nlohmann::json::object());
  o.max_iterations = j.value("max_iterations", o.max_iterations);
  o.max_correspondence_mm = j.value("max_correspondence_mm", o.max_correspondence_mm);
  o.kernel = kernel_of(j.value("kernel", "huber"));
  o.kernel_scale_mm = j.value("kernel_scale_mm", o.kernel_scale_mm);
  o.rotation_epsilon_deg = j.value("rotation_epsilon_deg", o.rotation_epsilon_deg);
  o.translation_epsilon_mm = j.value("translation_epsilon_mm", o.translation_epsilon_mm);
  o.relative_rmse_epsilon = j.value("relative_rmse_epsilon", o.relative_rmse_epsilon);
  o.freeze_weak_directions = j.value("freeze_weak_directions", o.freeze_weak_directions);
  o.sample_points = j.value("sample_points", o.sample_points);
  o.threads = j.value("threads", o.threads);
  return o;
}

}  // namespace

tl::expected<RequestInputs, http::Response> read_request_inputs(const nlohmann::json& body,
                                                                artifacts::ArtifactClient& artifacts,
                                                                SurfaceCache& surfaces, const RegistrationLimits& limits) {
  RequestInputs in;
  if (body.contains("initial_transform")) {
    auto T = geom::decode_transform(body["initial_transform"], "/initial_transform");
    if (!T) return tl::unexpected(http::field_problem(T.error().pointer, T.error().message));
    in.T_init = *T;
  }
  in.icp = icp_options(body);

  const auto start = Clock::now();
  auto cad = read_cloud_artifact(artifacts, *artifacts::ArtifactId::parse(body["cad_sample"].get<std::string>()),
                                 "/cad_sample", limits);  // schema: an id
  if (!cad) return tl::unexpected(cad.error());
  in.cad_sample = std::move(cad->cloud);
  in.cad_dropped_non_finite = cad->dropped_non_finite;

  const nlohmann::json& scan = body["scan"];
  const bool mesh = scan.contains("mesh");  // schema: exactly one of cloud, mesh
  in.scan_pointer = mesh ? "/scan/mesh" : "/scan/cloud";
  auto surface = surfaces.get(*artifacts::ArtifactId::parse(scan[mesh ? "mesh" : "cloud"].get<std::string>()), mesh,
                              in.scan_pointer);
  if (!surface) return tl::unexpected(surface.error());
  in.scan = std::move(*surface);
  in.read_ms = ms_since(start) - in.scan.build_ms;
  return in;
}

nlohmann::json encode_inputs(const RequestInputs& in) {
  return {{"cad_points", in.cad_sample.points.size()},
          {"cad_dropped_non_finite", in.cad_dropped_non_finite},
          {"cad_normals", in.cad_sample.has_normals()},
          {"scan_points", in.scan.surface().cloud().points.size()},
          {"scan_dropped_non_finite", in.scan.entry->dropped_non_finite},
          {"scan_mesh", in.scan.surface().has_mesh()},
          {"scan_cached", in.scan.cached},
          {"scan_spacing_mm", in.scan.surface().spacing_mm()},
          {"scan_surfels", in.scan.surface().surfel_count()},
          {"scan_surfel_mm", in.scan.surface().surfel_mm()}};
}

}  // namespace seampath::registration_api
