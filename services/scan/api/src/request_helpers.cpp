#include "request_helpers.hpp"

#include "seampath/artifacts/error_status.hpp"
#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/http/problem.hpp"

namespace seampath::scan_api {
namespace {

cloud::CloudFormat cloud_format(const std::string& name) {  // the schema allows these three
  if (name == "ply") return cloud::CloudFormat::ply;
  if (name == "pcd") return cloud::CloudFormat::pcd;
  if (name == "xyz") return cloud::CloudFormat::xyz;
  return cloud::CloudFormat::detect;
}

}  // namespace

tl::expected<Eigen::Isometry3d, http::Response> optional_pose(const nlohmann::json& spec,
                                                              const std::string& key,
                                                              const std::string& at) {
  if (!spec.contains(key)) return Eigen::Isometry3d::Identity();
  auto pose = geom::decode_pose_isometry(spec[key], at + "/" + key);
  if (!pose) return tl::unexpected(http::field_problem(pose.error().pointer, pose.error().message));
  return *pose;
}

tl::expected<cloud::CloudRead, http::Response> read_cloud_input(artifacts::ArtifactClient& artifacts,
                                                               const nlohmann::json& spec,
                                                               const std::string& at) {
  const double mm_per_unit = geom::mm_per_unit(*geom::parse_units(spec.value("units", "mm")));  // schema: mm, m, in
  const std::string id = spec["cloud"].get<std::string>();
  auto blob = artifacts.get(*artifacts::ArtifactId::parse(id));  // schema: an id
  if (!blob && blob.error().code == artifacts::ErrorCode::not_found) {
    // Say which member named it (a merge has many); the store's own message may name its paths.
    return tl::unexpected(http::problem_response(artifacts::http_status(blob.error().code), "No artifact " + id,
                                                 {{at + "/cloud", "no such artifact"}}));
  }
  if (!blob) return tl::unexpected(artifacts::problem_for(blob.error()));
  auto read = cloud::read_cloud(blob->bytes, cloud_format(spec.value("format", "")), mm_per_unit);
  if (!read) return tl::unexpected(http::field_problem(at + "/cloud", read.error().message));
  return std::move(*read);
}

}  // namespace seampath::scan_api
