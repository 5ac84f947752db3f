// seampath-scan: stripe decoding and cloud ingestion (DESIGN.md §5, default port 8082).
#include "seampath/scan_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

int main(int argc, char** argv) {
  return seampath::service::run_compute_service(
      argc, argv, "scan", 8082, {},
      [](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        seampath::scan_api::add_scan_routes(ctx.router, artifacts);
      });
}
