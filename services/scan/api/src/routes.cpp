#include "seampath/scan_api/routes.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "calibration_codec.hpp"
#include "merge_route.hpp"
#include "request_helpers.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/imaging/png.hpp"
#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/cloud/normals.hpp"
#include "seampath/scan/cloud_merge.hpp"
#include "seampath/scan/organised_mesh.hpp"
#include "seampath/scan/simulator.hpp"
#include "seampath/scan/stripe_decoder.hpp"
#include "seampath/service/json_request.hpp"

// The simulator's options under their JSON names (ranges checked by the schema); the pose and the
// thread count are set by the route.
namespace seampath::scan {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SimulationOptions, stripe_width_px, amplitude, ambient, blur_sigma_px,
                                                noise_sigma, seed)
}  // namespace seampath::scan

namespace seampath::scan_api {
namespace {

using http::field_problem;

// The one mapping of decode errors to HTTP.
http::Response problem_for(const scan::DecodeError& e) {
  switch (e.code) {
    case scan::DecodeErrorCode::size_mismatch: return field_problem("/calibration/width", e.message);
    case scan::DecodeErrorCode::bad_calibration: return field_problem("/calibration", e.message);
    case scan::DecodeErrorCode::unreadable_image: return field_problem("/image", e.message);
    case scan::DecodeErrorCode::no_stripes: break;
  }
  return http::problem_response(422, "No stripes detected: " + e.message);
}

// Normals where absent (PCA, oriented towards the sensor), then into the base frame.
geom::PointCloud finish_cloud(geom::PointCloud cloud, const Eigen::Isometry3d& T_base_sensor) {
  if (!cloud.has_normals()) cloud::estimate_normals(cloud);
  return geom::transformed(std::move(cloud), T_base_sensor);
}

// The cloud (points[i] from decoded.points[i]) with each point's stripe index and pixel, so
// that a point can be traced back to the image (issue 4 point 2).
std::string encode_decoded_ply(const geom::PointCloud& cloud, const scan::DecodedScan& decoded) {
  std::vector<std::int32_t> stripe, col;
  std::vector<float> row;
  for (const scan::DecodedPoint& p : decoded.points) {
    stripe.push_back(p.stripe);
    row.push_back(p.row);
    col.push_back(p.col);
  }
  const cloud::PlyScalarColumn columns[] = {{"stripe", std::span<const std::int32_t>(stripe)},
                                           {"row", std::span<const float>(row)},
                                           {"col", std::span<const std::int32_t>(col)}};
  return cloud::encode_ply(cloud, columns);
}

class ScanRoutes {
 public:
  explicit ScanRoutes(artifacts::ArtifactClient& artifacts) : artifacts_(artifacts) {}

  http::Response decode(http::Request& req) {
    auto body = service::parse_json_request(req, "scan-decode-request.schema.json");
    if (!body) return body.error();
    const scan::Calibration calib = decode_calibration((*body)["calibration"]);
    if (auto bad = scan::validate(calib)) return field_problem("/calibration" + bad->pointer, bad->message);
    const Detection detection = decode_detection((*body)["calibration"]);
    auto robot = geom::decode_pose_isometry((*body)["robot_pose"], "/robot_pose");
    if (!robot) return field_problem(robot.error().pointer, robot.error().message);
    auto hand_eye = geom::decode_pose_isometry((*body)["hand_eye"], "/hand_eye");
    if (!hand_eye) return field_problem(hand_eye.error().pointer, hand_eye.error().message);
    auto image_id = artifacts::ArtifactId::parse((*body)["image"].get<std::string>());
    auto blob = artifacts_.get(*image_id);
    if (!blob) return artifacts::problem_for(blob.error());

    const auto start = Clock::now();
    auto image = scan::read_image({reinterpret_cast<const std::uint8_t*>(blob->bytes.data()), blob->bytes.size()});
    if (!image) return problem_for(image.error());
    auto decoded = scan::decode(*image, calib, detection.decode);
    if (!decoded) return problem_for(decoded.error());
    geom::PointCloud cloud_S;
    for (const auto& p : decoded->points) cloud_S.points.push_back(p.p_S);
    cloud_S.normals = scan::grid_normals(*decoded, calib);
    const Eigen::Isometry3d T_base_S = *robot * *hand_eye;
    geom::PointCloud cloud = geom::transformed(std::move(cloud_S), T_base_S);
    geom::TriangleMesh mesh_S = detection.max_depth_jump_mm ? scan::grid_mesh(*decoded, calib, *detection.max_depth_jump_mm)
                                                            : scan::grid_mesh(*decoded, calib);
    geom::TriangleMesh mesh = geom::transformed(std::move(mesh_S), T_base_S);
    const double total_ms = ms_since(start);

    auto cloud_ref = artifacts_.put(encode_decoded_ply(cloud, *decoded), "application/x-ply");
    if (!cloud_ref) return artifacts::problem_for(cloud_ref.error());
    // The mesh carries its vertices' grid normals (the cloud's, same points in the same order):
    // online picking on the scan's points fits planes from them (cad's scan_probe).
    auto mesh_ref = artifacts_.put(cloud::encode_ply(mesh, cloud.normals), "application/x-ply");
    if (!mesh_ref) return artifacts::problem_for(mesh_ref.error());
    nlohmann::json report = {{"stripes_found", decoded->stripes_found},
                             {"segments_rejected", decoded->segments_rejected},
                             {"centres_rejected", decoded->centres_rejected},
                             {"links_dropped", decoded->links_dropped},
                             {"empty_columns", decoded->empty_columns},
                             {"mesh_triangles", mesh.triangles.size()},
                             {"timing_ms", {{"centres", decoded->ms_centres},
                                            {"indexing", decoded->ms_indexing},
                                            {"triangulation", decoded->ms_triangulation},
                                            {"total", total_ms}}}};
    return service::json_ok(200, {{"cloud", cloud_ref->id.str()}, {"mesh", mesh_ref->id.str()},
                                  {"points", cloud.points.size()}, {"report", std::move(report)}});
  }

  http::Response simulate(http::Request& req) {
    auto body = service::parse_json_request(req, "scan-simulate-request.schema.json");
    if (!body) return body.error();
    const scan::Calibration calib = decode_calibration((*body)["calibration"]);
    if (auto bad = scan::validate(calib)) return field_problem("/calibration" + bad->pointer, bad->message);
    Eigen::Isometry3d T_base_mesh = Eigen::Isometry3d::Identity();
    if (body->contains("mesh_pose")) {
      auto pose = geom::decode_pose_isometry((*body)["mesh_pose"], "/mesh_pose");
      if (!pose) return field_problem(pose.error().pointer, pose.error().message);
      T_base_mesh = *pose;
    }
    auto robot = geom::decode_pose_isometry((*body)["robot_pose"], "/robot_pose");
    if (!robot) return field_problem(robot.error().pointer, robot.error().message);
    auto hand_eye = geom::decode_pose_isometry((*body)["hand_eye"], "/hand_eye");
    if (!hand_eye) return field_problem(hand_eye.error().pointer, hand_eye.error().message);
    auto blob = artifacts_.get(*artifacts::ArtifactId::parse((*body)["mesh"].get<std::string>()));
    if (!blob) return artifacts::problem_for(blob.error());
    mesh::LoadOptions load;
    load.units = *geom::parse_units(body->value("units", "mm"));
    auto mesh = mesh::load_mesh(blob->bytes, load);
    if (!mesh) return field_problem("/mesh", mesh.error().message);

    auto options = body->value("options", nlohmann::json::object()).get<scan::SimulationOptions>();
    options.T_S_mesh = (*robot * *hand_eye).inverse() * T_base_mesh;  // S ← base ← mesh
    options.threads = 0;
    const scan::SimulatedScan sim = scan::simulate(mesh->mesh, calib, options);

    std::size_t lit = 0;
    for (std::uint8_t l : sim.lit) lit += l;
    const std::string png = imaging::encode_grey8_png(sim.width, sim.height, sim.image);
    const std::string depth_png = imaging::encode_depth_png(sim.width, sim.height, std::span<const double>(sim.depth));
    auto image_ref = artifacts_.put(png, "image/png");
    if (!image_ref) return artifacts::problem_for(image_ref.error());
    auto depth_ref = artifacts_.put(depth_png, "image/png");
    if (!depth_ref) return artifacts::problem_for(depth_ref.error());
    return service::json_ok(200, {{"image", image_ref->id.str()}, {"depth", depth_ref->id.str()}, {"lit_pixels", lit}});
  }

  http::Response cloud(http::Request& req) {
    auto body = service::parse_json_request(req, "scan-cloud-request.schema.json");
    if (!body) return body.error();
    auto pose = optional_pose(*body, "pose", "");
    if (!pose) return pose.error();
    const auto start = Clock::now();
    auto read = read_cloud_input(artifacts_, *body, "");
    if (!read) return read.error();
    geom::PointCloud cloud = finish_cloud(std::move(read->cloud), *pose);
    // An organised cloud's mesh, as decoding gives one: on the placed points themselves, with
    // depth measured from the placed sensor (the cloud frame's origin, where the normals face).
    std::optional<geom::TriangleMesh> mesh;
    if (read->grid) mesh = scan::organised_mesh(cloud, *read->grid, scan::kDefaultMaxDepthJumpMm, pose->translation());
    const double total_ms = ms_since(start);
    auto ref = artifacts_.put(cloud::encode_ply(cloud), "application/x-ply");
    if (!ref) return artifacts::problem_for(ref.error());
    nlohmann::json out = {{"cloud", ref->id.str()}, {"points", cloud.points.size()}};
    nlohmann::json report = {{"dropped_non_finite", read->dropped_non_finite}, {"timing_ms", {{"total", total_ms}}}};
    if (mesh) {
      auto mesh_ref = artifacts_.put(cloud::encode_ply(*mesh), "application/x-ply");
      if (!mesh_ref) return artifacts::problem_for(mesh_ref.error());
      out["mesh"] = mesh_ref->id.str();
      report["mesh_triangles"] = mesh->triangles.size();
    } else {
      report["mesh_reason"] = "unorganised cloud";  // no surface is guessed from scattered points
    }
    out["report"] = std::move(report);
    return service::json_ok(200, std::move(out));
  }

 private:
  artifacts::ArtifactClient& artifacts_;
};

}  // namespace

void add_scan_routes(http::Router& router, artifacts::ArtifactClient& artifacts, const ScanLimits& limits) {
  auto routes = std::make_shared<ScanRoutes>(artifacts);
  router.add(http::Method::post, "/v1/scans/decode", [routes](http::Request& r) { return routes->decode(r); });
  router.add(http::Method::post, "/v1/scans/cloud", [routes](http::Request& r) { return routes->cloud(r); });
  router.add(http::Method::post, "/v1/scans/merge",
             [&artifacts, limits](http::Request& r) { return merge_patches(r, artifacts, limits); });
  router.add(http::Method::post, "/v1/scans/simulate", [routes](http::Request& r) { return routes->simulate(r); });
}

}  // namespace seampath::scan_api
