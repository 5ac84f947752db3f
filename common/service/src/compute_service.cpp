#include "seampath/service/compute_service.hpp"

#include <memory>
#include <stdexcept>

namespace po = boost::program_options;

namespace seampath::service {

int run_compute_service(int argc, char** argv, std::string name, std::uint16_t default_port,
                        ComputeOptions extra_options, ComputeSetup setup) {
  ServiceSpec spec;
  spec.name = std::move(name);
  spec.default_port = default_port;
  spec.add_options = [extra_options](po::options_description& desc) {
    if (extra_options) extra_options(desc);
    desc.add_options()
      ("artifacts-url", po::value<std::string>()->default_value("http://127.0.0.1:8080"), "orchestrator URL for artifacts")
      ("artifacts-dir", po::value<std::string>()->default_value(""), "local artifact directory (standalone)")
      ("artifacts-token", po::value<std::string>()->default_value(""), "bearer token for the orchestrator's artifact API (role operator: services store their outputs)");
  };
  // Owned here, outside the spec's setup, so that it outlives the server that uses it.
  auto client = std::make_shared<std::unique_ptr<artifacts::ArtifactClient>>();
  spec.setup = [setup, client](ServiceContext& ctx) {
    // A directory, when given, wins over the URL (whose default points at a local orchestrator).
    const auto& dir = ctx.options["artifacts-dir"].as<std::string>();
    auto opened = dir.empty() ? artifacts::connect_artifacts_url(ctx.options["artifacts-url"].as<std::string>(),
                                                                     ctx.options["artifacts-token"].as<std::string>())
                              : artifacts::open_artifacts_dir(dir);
    if (!opened) throw std::invalid_argument("artifacts: " + opened.error().message);
    *client = std::move(*opened);
    if (setup) setup(ctx, **client);
  };
  return run_service(argc, argv, spec);
}

}  // namespace seampath::service
