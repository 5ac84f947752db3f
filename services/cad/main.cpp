// seampath-cad: mesh loading, picking, tool frames and visible-surface sampling (DESIGN.md §5, port 8081).
#include <memory>

#include "seampath/cad_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  std::shared_ptr<seampath::cad_api::CadService> state;  // outlives the server
  seampath::service::ComputeOptions extra = [](po::options_description& desc) {
    const seampath::cad_api::CadLimits d;
    desc.add_options()
      ("max-triangles", po::value<std::size_t>()->default_value(d.max_triangles), "largest mesh accepted")
      ("max-mesh-bytes", po::value<std::size_t>()->default_value(d.max_mesh_bytes), "largest mesh file accepted")
      ("mesh-cache-bytes", po::value<std::size_t>()->default_value(d.cache_bytes), "memory for cached meshes and their scenes")
      ("mesh-cache-entries", po::value<std::size_t>()->default_value(d.cache_entries), "meshes kept in the cache");
  };
  return seampath::service::run_compute_service(argc, argv, "cad", 8081, extra,
      [&state](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        seampath::cad_api::CadLimits limits;
        limits.max_triangles = ctx.options["max-triangles"].as<std::size_t>();
        limits.max_mesh_bytes = ctx.options["max-mesh-bytes"].as<std::size_t>();
        limits.cache_bytes = ctx.options["mesh-cache-bytes"].as<std::size_t>();
        limits.cache_entries = ctx.options["mesh-cache-entries"].as<std::size_t>();
        state = seampath::cad_api::add_cad_routes(ctx.router, artifacts, limits);
      });
}
