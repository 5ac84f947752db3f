#include "artifact_inputs.hpp"

#include "problems.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/cloud/cloud_io.hpp"

namespace seampath::registration_api {
namespace {

constexpr registration::ScanSurfaceOptions kCoreDefaults{};
static_assert(RegistrationLimits{}.surfel_min_points == kCoreDefaults.surfel_min_points &&
                  RegistrationLimits{}.surfel_points == kCoreDefaults.surfel_points,
              "the service's surfel defaults are the core's");

http::Response too_many(const std::string& pointer, std::size_t n, std::size_t limit, const char* what) {
  const std::string message = std::to_string(n) + " " + what + " exceed the limit of " + std::to_string(limit) +
                              " (--max-points)";
  return http::problem_response(413, message, {{pointer, message}});
}

}  // namespace

tl::expected<artifacts::Blob, http::Response> fetch_artifact(artifacts::ArtifactClient& artifacts,
                                                             const artifacts::ArtifactId& id, const std::string& pointer) {
  auto blob = artifacts.get(id);
  if (!blob && blob.error().code == artifacts::ErrorCode::not_found) {
    // Name the member; the store's own message may name its paths.
    return tl::unexpected(http::problem_response(artifacts::http_status(blob.error().code), "No artifact " + id.str(),
                                                 {{pointer, "no such artifact"}}));
  }
  if (!blob) return tl::unexpected(artifacts::problem_for(blob.error()));
  return std::move(*blob);
}

tl::expected<CloudArtifact, http::Response> read_cloud_artifact(artifacts::ArtifactClient& artifacts,
                                                                const artifacts::ArtifactId& id,
                                                                const std::string& pointer,
                                                                const RegistrationLimits& limits) {
  auto blob = fetch_artifact(artifacts, id, pointer);
  if (!blob) return tl::unexpected(blob.error());
  auto read = cloud::read_cloud(blob->bytes, cloud::CloudFormat::detect, 1.0);
  if (!read) return tl::unexpected(http::field_problem(pointer, read.error().message));
  if (read->cloud.points.size() > limits.max_points)
    return tl::unexpected(too_many(pointer, read->cloud.points.size(), limits.max_points, "points"));
  return CloudArtifact{std::move(read->cloud), read->dropped_non_finite};
}

tl::expected<ScanRead, http::Response> read_scan_surface(artifacts::ArtifactClient& artifacts,
                                                         const artifacts::ArtifactId& id, bool mesh,
                                                         const std::string& pointer, const RegistrationLimits& limits) {
  const auto start = Clock::now();
  if (!mesh) {
    auto cloud = read_cloud_artifact(artifacts, id, pointer, limits);
    if (!cloud) return tl::unexpected(cloud.error());
    const double read_ms = ms_since(start);
    const auto build = Clock::now();
    registration::ScanSurfaceOptions options;
    options.surfel_min_points = limits.surfel_min_points;
    options.surfel_points = limits.surfel_points;
    auto surface = registration::ScanSurface::from_cloud(std::move(cloud->cloud), options);
    if (!surface) return tl::unexpected(problem_for(surface.error(), pointer));
    return ScanRead{std::move(*surface), cloud->dropped_non_finite, read_ms, ms_since(build)};
  }
  auto blob = fetch_artifact(artifacts, id, pointer);
  if (!blob) return tl::unexpected(blob.error());
  mesh::LoadOptions load;
  load.max_triangles = 2 * limits.max_points;  // a grid mesh has about two triangles per vertex
  auto loaded = mesh::load_mesh(blob->bytes, load);
  if (!loaded && loaded.error().code == mesh::LoadErrorCode::too_many_triangles)
    return tl::unexpected(http::problem_response(413, loaded.error().message, {{pointer, loaded.error().message}}));
  if (!loaded) return tl::unexpected(http::field_problem(pointer, loaded.error().message));
  if (loaded->mesh.vertices.size() > limits.max_points)
    return tl::unexpected(too_many(pointer, loaded->mesh.vertices.size(), limits.max_points, "vertices"));
  const double read_ms = ms_since(start);
  const auto build = Clock::now();
  auto surface = registration::ScanSurface::from_mesh(std::move(loaded->mesh));
  if (!surface) return tl::unexpected(problem_for(surface.error(), pointer));
  return ScanRead{std::move(*surface), 0, read_ms, ms_since(build)};
}

}  // namespace seampath::registration_api
