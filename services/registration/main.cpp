// seampath-registration: ICP, global and local RMSE, control points and verdict (DESIGN.md §5,
// port 8083).
#include "seampath/registration_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

#include <stdexcept>

namespace po = boost::program_options;

int main(int argc, char** argv) {
  seampath::registration_api::RegistrationLimits limits;  // the flags below fill it in
  seampath::service::ComputeOptions extra = [&limits](po::options_description& desc) {
    const seampath::registration_api::RegistrationLimits d;
    desc.add_options()
      ("surface-cache", po::value<std::size_t>(&limits.surface_cache)->default_value(d.surface_cache), "scan surfaces (k-d tree, local planes) kept by scan artifact id; 0 = none")
      ("max-points", po::value<std::size_t>(&limits.max_points)->default_value(d.max_points), "most points in one cloud (CAD sample, scan) or vertices in a scanned mesh")
      ("max-control-points", po::value<std::size_t>(&limits.max_control_points)->default_value(d.max_control_points), "most control points in one verify request")
      ("surfel-min-points", po::value<std::size_t>(&limits.surfel_min_points)->default_value(d.surfel_min_points), "scan clouds with normals of at least this many points are measured through surfels (voxel means, noise averaged); 0 = never")
      ("surfel-points", po::value<double>(&limits.surfel_points)->default_value(d.surfel_points), "scan points per surfel (sets the voxel)");
  };
  return seampath::service::run_compute_service(
      argc, argv, "registration", 8083, extra,
      [&limits](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        if (!(limits.surfel_points >= 1)) throw std::invalid_argument("--surfel-points must be >= 1");
        // The router's handlers keep the service state alive.
        seampath::registration_api::add_registration_routes(ctx.router, artifacts, limits);
      });
}
