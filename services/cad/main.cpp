// seampath-cad: mesh loading, picking, tool frames and visible-surface sampling (DESIGN.md §5, port 8081).
#include <memory>

#include "seampath/cad_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  std::shared_ptr<seampath::cad_api::CadService> state;  // outlives the server
  seampath::cad_api::CadLimits limits;                     // the flags below fill it in
  seampath::service::ComputeOptions extra = [&limits](po::options_description& desc) {
    const seampath::cad_api::CadLimits d;
    desc.add_options()
      ("max-triangles", po::value<std::size_t>(&limits.max_triangles)->default_value(d.max_triangles), "largest mesh accepted")
      ("max-mesh-bytes", po::value<std::size_t>(&limits.max_mesh_bytes)->default_value(d.max_mesh_bytes), "largest mesh file accepted")
      ("mesh-cache-bytes", po::value<std::size_t>(&limits.cache_bytes)->default_value(d.cache_bytes), "memory for cached meshes and their scenes")
      ("mesh-cache-entries", po::value<std::size_t>(&limits.cache_entries)->default_value(d.cache_entries), "meshes kept in the cache");
  };
  return seampath::service::run_compute_service(argc, argv, "cad", 8081, extra,
      [&state, &limits](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        state = seampath::cad_api::add_cad_routes(ctx.router, artifacts, limits);
      });
}
