#pragma once
// HTTP shell of the cad service (DESIGN.md §5): parse, validate, call seampath_cad_core, serialise.
#include <cstddef>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/router.hpp"

namespace seampath::cad_api {

struct CadLimits {
  std::size_t max_triangles = 5'000'000;
  std::size_t cache_bytes = 2ull << 30;  // parsed meshes + Embree scenes
  std::size_t cache_entries = 64;
  std::size_t max_mesh_bytes = 512ull << 20;
};

class CadService;  // the mesh cache and the handlers' shared state

// Registers /v1/meshes…; the returned state must outlive the router.
std::shared_ptr<CadService> add_cad_routes(http::Router& router, artifacts::ArtifactClient& artifacts,
                                           const CadLimits& limits);

}  // namespace seampath::cad_api
