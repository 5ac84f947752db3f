#include "seampath/service/compute_service.hpp"

#include <memory>
#include <stdexcept>

namespace po = boost::program_options;

namespace seampath::service {
namespace {

// The artifact flags, bound by add_options (po::notify fills them in).
struct ArtifactFlags {
  std::string url;
  std::string dir;
  std::string token;
};

}  // namespace

int run_compute_service(int argc, char** argv, std::string name, std::uint16_t default_port,
                        ComputeOptions extra_options, ComputeSetup setup) {
  ServiceSpec spec;
  spec.name = std::move(name);
  spec.default_port = default_port;
  auto flags = std::make_shared<ArtifactFlags>();
  spec.add_options = [extra_options, flags](po::options_description& desc) {
    if (extra_options) extra_options(desc);
    desc.add_options()
      ("artifacts-url", po::value<std::string>(&flags->url)->default_value("http://127.0.0.1:8080"), "orchestrator URL for artifacts")
      ("artifacts-dir", po::value<std::string>(&flags->dir)->default_value(""), "local artifact directory (standalone)")
      ("artifacts-token", po::value<std::string>(&flags->token)->default_value(""), "bearer token for the orchestrator's artifact API (role operator: services store their outputs)");
  };
  // Owned here, outside the spec's setup, so that it outlives the server that uses it.
  auto client = std::make_shared<std::unique_ptr<artifacts::ArtifactClient>>();
  spec.setup = [setup, client, flags](ServiceContext& ctx) {
    // A directory, when given, wins over the URL (whose default points at a local orchestrator).
    auto opened = flags->dir.empty() ? artifacts::connect_artifacts_url(flags->url, flags->token)
                                     : artifacts::open_artifacts_dir(flags->dir);
    if (!opened) throw std::invalid_argument("artifacts: " + opened.error().message);
    *client = std::move(*opened);
    if (setup) setup(ctx, **client);
  };
  return run_service(argc, argv, spec);
}

}  // namespace seampath::service
