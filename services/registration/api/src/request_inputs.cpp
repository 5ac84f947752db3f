#include "request_inputs.hpp"

#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/http/problem.hpp"

// The JSON names of the core's ICP options (registration-register-request.schema.json, which
// checks the ranges first). A member left out keeps the core's default; so do the options the
// API does not expose (min_points, unit_ratio_limit, …). The first name of an enum is the one an
// unknown string would map to, which the schema's enum never lets through.
namespace seampath::registration {
NLOHMANN_JSON_SERIALIZE_ENUM(IcpMethod, {{IcpMethod::point_to_plane, "point_to_plane"},
                                         {IcpMethod::point_to_point, "point_to_point"},
                                         {IcpMethod::symmetric, "symmetric"}})
NLOHMANN_JSON_SERIALIZE_ENUM(RobustKernel,
                             {{RobustKernel::huber, "huber"}, {RobustKernel::none, "none"}, {RobustKernel::tukey, "tukey"}})
NLOHMANN_JSON_SERIALIZE_ENUM(PairPlane, {{PairPlane::cad, "cad"}, {PairPlane::scan, "scan"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(IcpOptions, max_iterations, max_correspondence_mm, kernel, plane,
                                                kernel_scale_mm, rotation_epsilon_deg, translation_epsilon_mm,
                                                relative_rmse_epsilon, freeze_weak_directions, sample_points, threads)
}  // namespace seampath::registration

namespace seampath::registration_api {
namespace {

registration::IcpOptions icp_options(const nlohmann::json& body) {
  auto o = body.value("options", nlohmann::json::object()).get<registration::IcpOptions>();
  o.method = body.value("method", registration::IcpMethod::point_to_plane);  // a top-level member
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
