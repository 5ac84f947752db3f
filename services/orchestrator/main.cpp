// seampath-orchestrator: artifact store and job sequencing (DESIGN.md §5, default port 8080).
#include <optional>
#include <stdexcept>

#include "seampath/orchestrator/artifact_store.hpp"
#include "seampath/orchestrator_api/artifact_routes.hpp"
#include "seampath/service/service.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  std::optional<seampath::orchestrator::ArtifactStore> store;  // outlives the server
  seampath::service::ServiceSpec spec;
  spec.name = "orchestrator";
  spec.default_port = 8080;
  spec.add_options = [](po::options_description& desc) {
    desc.add_options()
      ("data-dir", po::value<std::string>()->default_value("./seampath-data"), "artifact blobs and the SQLite database")
      ("max-artifact-bytes", po::value<std::uint64_t>()->default_value(1ull << 30), "largest artifact accepted")
      ("cad-url", po::value<std::string>()->default_value("http://127.0.0.1:8081"), "cad service")
      ("scan-url", po::value<std::string>()->default_value("http://127.0.0.1:8082"), "scan service")
      ("registration-url", po::value<std::string>()->default_value("http://127.0.0.1:8083"), "registration service")
      ("export-url", po::value<std::string>()->default_value("http://127.0.0.1:8084"), "export service");
  };
  spec.setup = [&store](seampath::service::ServiceContext& ctx) {
    auto opened = seampath::orchestrator::ArtifactStore::open(ctx.options["data-dir"].as<std::string>(),
                                                               ctx.options["max-artifact-bytes"].as<std::uint64_t>());
    if (!opened) throw std::runtime_error("artifact store: " + opened.error().message);
    store.emplace(std::move(*opened));
    seampath::orchestrator_api::add_artifact_routes(ctx.router, *store);
  };
  return seampath::service::run_service(argc, argv, spec);
}
