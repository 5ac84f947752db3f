// seampath-export: robot programs from a verified path (DESIGN.md §5, default port 8084).
#include "seampath/export_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(
      argc, argv, "export", 8084, {},
      [](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        seampath::export_api::add_export_routes(ctx.router, artifacts);
      });
}
