// seampath-scan: stripe decoding, cloud ingestion, merge and simulation (DESIGN.md §5, port 8082).
#include "seampath/scan_api/routes.hpp"
#include "seampath/service/compute_service.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  seampath::scan_api::ScanLimits limits;  // the flags below fill it in
  seampath::service::ComputeOptions extra = [&limits](po::options_description& desc) {
    const seampath::scan_api::ScanLimits d;
    desc.add_options()
      ("max-merge-patches", po::value<std::size_t>(&limits.max_merge_patches)->default_value(d.max_merge_patches), "most patches in one merge request");
  };
  return seampath::service::run_compute_service(
      argc, argv, "scan", 8082, extra,
      [&limits](seampath::service::ServiceContext& ctx, seampath::artifacts::ArtifactClient& artifacts) {
        seampath::scan_api::add_scan_routes(ctx.router, artifacts, limits);
      });
}
