#pragma once
// Reading the artifacts a registration request names: the CAD sample (a cloud) and the scan (a
// cloud or a scanned mesh), bounded by the service's limits. Errors are the problem to send and
// name the request member (`pointer`) that held the id.
#include <chrono>
#include <cstddef>
#include <string>

#include <tl/expected.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/geometry/types.hpp"
#include "seampath/http/message.hpp"
#include "seampath/registration/scan_surface.hpp"
#include "seampath/registration_api/routes.hpp"

namespace seampath::registration_api {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The artifact's bytes; 404 naming `pointer` when it does not exist, other store errors as
// artifacts::problem_for (the mapping the scan routes use).
tl::expected<artifacts::Blob, http::Response> fetch_artifact(artifacts::ArtifactClient& artifacts,
                                                             const artifacts::ArtifactId& id, const std::string& pointer);

struct CloudArtifact {
  geom::PointCloud cloud;  // mm, as stored (no unit scaling: a unit error is for the core to flag)
  std::size_t dropped_non_finite = 0;
};

// A PLY or PCD cloud: 422 at `pointer` for bytes that are no cloud (or hold no finite point),
// 413 at `pointer` beyond limits.max_points.
tl::expected<CloudArtifact, http::Response> read_cloud_artifact(artifacts::ArtifactClient& artifacts,
                                                                const artifacts::ArtifactId& id,
                                                                const std::string& pointer,
                                                                const RegistrationLimits& limits);

struct ScanRead {
  registration::ScanSurface surface;
  std::size_t dropped_non_finite = 0;  // cloud points with a NaN/Inf coordinate, not in the surface
  double read_ms = 0;   // fetch + parse
  double build_ms = 0;  // ScanSurface (k-d tree; local planes are computed later, on first use)
};

// The scan as a ScanSurface: a cloud artifact, or (mesh = true) a scanned-mesh artifact in any
// format mesh::load_mesh reads. Core errors through problem_for with `pointer`.
tl::expected<ScanRead, http::Response> read_scan_surface(artifacts::ArtifactClient& artifacts,
                                                                          const artifacts::ArtifactId& id, bool mesh,
                                                                          const std::string& pointer,
                                                                          const RegistrationLimits& limits);

}  // namespace seampath::registration_api
