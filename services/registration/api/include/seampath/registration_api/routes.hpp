#pragma once
// HTTP shell of the registration service (DESIGN.md §5): POST /v1/register and POST /v1/verify
// parse and validate, read the artifacts, call seampath_registration_core, serialise.
#include <cstddef>
#include <memory>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/router.hpp"

namespace seampath::registration_api {

struct RegistrationLimits {
  std::size_t max_points = 5'000'000;     // per cloud (CAD sample, scan) or scanned-mesh vertices
  std::size_t max_control_points = 1000;  // per verify request
  std::size_t surface_cache = 4;          // scan surfaces kept, by scan artifact id (0: none)
  std::size_t max_body_bytes = 16u << 20; // JSON bodies (1000 control points in cad's form ≈ 1 MB)
  // Scan clouds with normals of at least this many points become surfels (0: never), of about
  // surfel_points points each (the core's ScanSurfaceOptions defaults; artifact_inputs.cpp
  // checks that they agree).
  std::size_t surfel_min_points = 250000;
  double surfel_points = 16;
};

class RegistrationService;  // the surface cache and the handlers' shared state

// Registers /v1/register and /v1/verify; `artifacts` and the returned state must outlive the router.
std::shared_ptr<RegistrationService> add_registration_routes(http::Router& router, artifacts::ArtifactClient& artifacts,
                                                             const RegistrationLimits& limits = {});

}  // namespace seampath::registration_api
