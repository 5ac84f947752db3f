#include "seampath/cad_api/routes.hpp"


#include "cad_codec.hpp"
#include "cad_problems.hpp"
#include "mesh_cache.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/imaging/png.hpp"
#include "seampath/raycast/ray_batches.hpp"
#include "seampath/service/json_request.hpp"

namespace seampath::cad_api {

class CadService {
 public:
  CadService(artifacts::ArtifactClient& artifacts, const CadLimits& limits)
      : artifacts_(artifacts), cache_(artifacts, limits) {}

  http::Response load(http::Request& req);
  http::Response summary(http::Request& req);
  http::Response pick(http::Request& req);
  http::Response path(http::Request& req);
  http::Response visible(http::Request& req);

 private:
  tl::expected<std::shared_ptr<const CachedMesh>, http::Response> mesh_of(const http::Request& req);
  // Picks on the mesh's triangles (surface "triangles") or on the surface its points give ("points").
  tl::expected<std::vector<cad::Pick>, http::Response> picks_on(const std::shared_ptr<const CachedMesh>& mesh,
                                                                const std::vector<raycast::Ray>& rays, bool on_points,
                                                                double clearance_mm);
  tl::expected<MeshKey, http::Response> key_from_raw(const http::Request& req, std::string_view media_type);
  artifacts::ArtifactClient& artifacts_;
  MeshCache cache_;
};

namespace {

nlohmann::json encode_summary(const CachedMesh& m) {
  const auto& r = m.loaded.report;
  nlohmann::json out = {{"mesh_id", m.key.id()},
                        {"artifact", m.key.artifact.str()},
                        {"units", geom::to_string(m.key.units)},
                        {"vertices", r.vertices},
                        {"triangles", r.triangles},
                        {"bbox", geom::encode_aabb(m.loaded.mesh.bbox())},
                        {"dropped_triangles", r.dropped_triangles},
                        {"boundary_edges", r.boundary_edges},
                        {"non_manifold_edges", r.non_manifold_edges},
                        {"warnings", r.warnings}};
  if (!m.key.format.empty()) out["format"] = m.key.format;
  return out;
}

http::Response created(const CachedMesh& m) {
  http::Response res = service::json_ok(201, encode_summary(m));
  res.headers.set("location", "/v1/meshes/" + m.key.id());
  return res;
}

}  // namespace

tl::expected<MeshKey, http::Response> CadService::key_from_raw(const http::Request& req, std::string_view media_type) {
  MeshKey key{*artifacts::ArtifactId::from_hex(std::string(64, '0')), geom::Units::mm, {}, std::nullopt};
  if (auto units = req.query_param("units")) {
    auto parsed = geom::parse_units(*units);
    if (!parsed) return tl::make_unexpected(http::problem_response(400, "Query parameter units must be mm, m or in."));
    key.units = *parsed;
  }
  std::string format = req.query_param("format") ? std::string(*req.query_param("format"))
                                                 : mesh::format_from_media_type(media_type);
  if (!format.empty() && !mesh::is_mesh_format(format)) {
    return tl::make_unexpected(http::problem_response(415, "Unsupported mesh format '" + format + "'."));
  }
  key.format = std::move(format);
  return key;
}

http::Response CadService::load(http::Request& req) {
  const std::string media_type(req.headers.get("content-type").value_or("application/octet-stream"));
  if (service::is_json_media_type(media_type)) {
    auto body = service::parse_json_request(req, "cad-mesh-request.schema.json");
    if (!body) return body.error();
    MeshKey key{*artifacts::ArtifactId::parse((*body)["artifact"].get<std::string>()),
                *geom::parse_units(body->value("units", "mm")), body->value("format", ""), std::nullopt};
    if (body->contains("pose")) {
      // Checked here (unit quaternion, finite) and stored in a canonical form, so that the same
      // placement gives the same mesh id.
      auto pose = geom::decode_pose_isometry((*body)["pose"], "/pose");
      if (!pose) return http::field_problem(pose.error().pointer, pose.error().message);
      // Canonical: numbers as doubles, q and −q (one rotation) as the one with w ≥ 0.
      const auto& given = (*body)["pose"];
      const double sign = given["quaternion"][0].get<double>() < 0 ? -1.0 : 1.0;
      nlohmann::json canonical = {{"position", nlohmann::json::array()}, {"quaternion", nlohmann::json::array()}};
      for (const auto& v : given["position"]) canonical["position"].push_back(v.get<double>());
      for (const auto& v : given["quaternion"]) canonical["quaternion"].push_back(0.0 + sign * v.get<double>());
      auto stored = artifacts_.put(canonical.dump(), "application/json");
      if (!stored) return artifacts::problem_for(stored.error());
      key.placement = stored->id;
    }
    auto mesh = cache_.get(key);
    return mesh ? created(**mesh) : mesh.error();
  }
  if (req.body.empty()) return http::problem_response(400, "The request body is empty; send a mesh file or JSON {\"artifact\": id}.");
  auto key = key_from_raw(req, media_type);
  if (!key) return key.error();
  auto stored = artifacts_.put(req.body, media_type);
  if (!stored) return artifacts::problem_for(stored.error());
  key->artifact = stored->id;
  auto mesh = cache_.put(*key, req.body);
  return mesh ? created(**mesh) : mesh.error();
}

tl::expected<std::shared_ptr<const CachedMesh>, http::Response> CadService::mesh_of(const http::Request& req) {
  auto key = parse_mesh_id(req.param("mesh_id"));
  if (!key) return tl::make_unexpected(http::problem_response(404, "No mesh " + std::string(req.param("mesh_id")) + "."));
  auto mesh = cache_.get(*key);
  // An id that is well formed but whose artifact does not exist is an unknown mesh too.
  if (!mesh && mesh.error().status == 404) {
    return tl::make_unexpected(http::problem_response(404, "No mesh " + key->id() + ": its artifact is not in the store."));
  }
  return mesh;
}

tl::expected<std::vector<cad::Pick>, http::Response> CadService::picks_on(const std::shared_ptr<const CachedMesh>& mesh,
                                                                          const std::vector<raycast::Ray>& rays,
                                                                          bool on_points, double clearance_mm) {
  if (!on_points) return cad::pick(*mesh->scene, mesh->loaded.mesh, rays, 0, clearance_mm);
  auto points = cache_.points_of(mesh);
  if (!points) return tl::make_unexpected(points.error());
  // The probe marches the ray in millimetres: unit directions (p1, p2 do not depend on the length).
  std::vector<raycast::Ray> unit(rays);
  for (auto& r : unit) r.direction.normalize();
  // The probe is read-only: chunks of rays on the worker threads (about 50 µs a ray on one).
  std::vector<cad::Pick> picks(unit.size());
  const std::span<const raycast::Ray> all(unit);
  raycast::parallel_ray_chunks(unit.size(), 0, [&](std::size_t begin, std::size_t end) {
    const auto part = cad::pick_on_points((*points)->probe, (*points)->bounds, all.subspan(begin, end - begin), clearance_mm);
    std::copy(part.begin(), part.end(), picks.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  return picks;
}

http::Response CadService::summary(http::Request& req) {
  auto mesh = mesh_of(req);
  return mesh ? service::json_ok(200, encode_summary(**mesh)) : mesh.error();
}

http::Response CadService::pick(http::Request& req) {
  // Bulk rays may come as binary (DESIGN.md §1: bulk data travels in its own format), which
  // skips the JSON parse and schema walk that dominate a 10,000-ray JSON request.
  const bool binary = req.headers.get("content-type") == kBinaryRaysMediaType;
  tl::expected<std::vector<raycast::Ray>, http::Response> rays;
  double clearance_mm = cad::kDefaultClearanceMm;  // a binary body takes the defaults
  bool on_points = false;
  if (binary) {
    rays = decode_binary_rays(req.body, kMaxPickRays);
  } else {
    auto body = service::parse_json_request(req, "cad-pick-request.schema.json");
    if (!body) return body.error();
    rays = decode_rays((*body)["rays"], "/rays");
    clearance_mm = body->value("clearance_mm", clearance_mm);  // schema: positive, bounded
    on_points = body->value("surface", "triangles") == "points";
  }
  if (!rays) return rays.error();
  auto mesh = mesh_of(req);
  if (!mesh) return mesh.error();
  auto picks = picks_on(*mesh, *rays, on_points, clearance_mm);
  if (!picks) return picks.error();
  return http::json_response(200, encode_picks(*picks));
}

http::Response CadService::path(http::Request& req) {
  auto body = service::parse_json_request(req, "cad-path-request.schema.json");
  if (!body) return body.error();
  auto mesh = mesh_of(req);
  if (!mesh) return mesh.error();
  std::vector<path::ControlPointInput> points;
  const std::string list = body->contains("rays") ? "/rays" : "/points";
  const nlohmann::json approach = body->value("approach", nlohmann::json::object());
  if (body->contains("rays")) {
    auto rays = decode_rays((*body)["rays"], "/rays");
    if (!rays) return rays.error();
    const double clearance_mm = approach.value("clearance_mm", cad::kDefaultClearanceMm);  // schema: positive
    const bool on_points = body->value("surface", "triangles") == "points";
    auto picks = picks_on(*mesh, *rays, on_points, clearance_mm);
    if (!picks) return picks.error();
    for (std::size_t i = 0; i < picks->size(); ++i) {
      if (!(*picks)[i].hit)
        return field_problem("/rays/" + std::to_string(i),
                             on_points ? "the ray meets no surface of the mesh's points" : "the ray misses the mesh");
      points.push_back({(*picks)[i].p1, (*picks)[i].p2});
    }
  } else {
    for (std::size_t i = 0; i < (*body)["points"].size(); ++i) {
      const auto& pt = (*body)["points"][i];
      const std::string at = "/points/" + std::to_string(i);
      auto p1 = geom::decode_point(pt["p1"], at + "/p1");
      auto p2 = geom::decode_point(pt["p2"], at + "/p2");
      if (!p1) return field_problem(p1.error().pointer, p1.error().message);
      if (!p2) return field_problem(p2.error().pointer, p2.error().message);
      points.push_back({*p1, *p2});
    }
  }
  path::PathOptions options;
  if (approach.value("mode", "bbox") == "offset") options.approach = path::ApproachMode::offset;
  options.offset_mm = approach.value("offset_mm", options.offset_mm);
  auto frames = path::build_path(points, options);
  if (!frames) return problem_for(frames.error(), list);
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < frames->size(); ++i) out.push_back(encode_control_point(i, points[i], (*frames)[i]));
  return service::json_ok(200, {{"approach_mode", options.approach == path::ApproachMode::offset ? "offset" : "bbox"},
                                {"control_points", std::move(out)}});
}

http::Response CadService::visible(http::Request& req) {
  auto body = service::parse_json_request(req, "cad-visible-request.schema.json");
  if (!body) return body.error();
  auto mesh = mesh_of(req);
  if (!mesh) return mesh.error();
  auto options = decode_visibility(*body);
  if (!options) return options.error();
  auto sights = decode_sights(body->value("points", nlohmann::json::array()), "/points");  // schema: ≤ 10,000
  if (!sights) return sights.error();
  auto surface = cad::sample_visible_surface(*(*mesh)->scene, (*mesh)->loaded.mesh, *options);
  if (!surface) return problem_for(surface.error());
  nlohmann::json states = nlohmann::json::array();
  if (body->contains("points")) {
    auto seen = cad::point_visibility(*(*mesh)->scene, *options, *sights);
    if (!seen) return problem_for(seen.error());
    for (const cad::PointState s : *seen) states.push_back(cad::to_string(s));
  }
  auto cloud = artifacts_.put(cloud::encode_ply(surface->samples), "application/x-ply");
  if (!cloud) return artifacts::problem_for(cloud.error());
  nlohmann::json out = {{"cloud", cloud->id.str()},
                        {"count", surface->samples.points.size()},
                        {"visible_area_mm2", surface->visible_area_mm2}};
  if (surface->depth) {
    const auto& depth = *surface->depth;
    auto png = artifacts_.put(imaging::encode_depth_png(depth.width, depth.height, std::span<const float>(depth.depth_mm)), "image/png");
    if (!png) return artifacts::problem_for(png.error());
    out["depth_image"] = png->id.str();
  }
  if (body->contains("points")) out["point_visibility"] = std::move(states);
  return service::json_ok(200, out);
}

std::shared_ptr<CadService> add_cad_routes(http::Router& router, artifacts::ArtifactClient& artifacts,
                                           const CadLimits& limits) {
  auto service = std::make_shared<CadService>(artifacts, limits);
  auto bind = [service](http::Response (CadService::*fn)(http::Request&)) {
    return [service, fn](http::Request& req) { return ((*service).*fn)(req); };
  };
  http::RouteOptions upload;
  upload.max_body_bytes = limits.max_mesh_bytes;
  router.add(http::Method::post, "/v1/meshes", bind(&CadService::load), upload);
  router.add(http::Method::get, "/v1/meshes/{mesh_id}", bind(&CadService::summary));
  http::RouteOptions queries;
  queries.max_body_bytes = 64u << 20;  // 100,000 rays as JSON fit in ~15 MB
  router.add(http::Method::post, "/v1/meshes/{mesh_id}/pick", bind(&CadService::pick), queries);
  router.add(http::Method::post, "/v1/meshes/{mesh_id}/path", bind(&CadService::path), queries);
  router.add(http::Method::post, "/v1/meshes/{mesh_id}/visible", bind(&CadService::visible), queries);
  return service;
}

}  // namespace seampath::cad_api
