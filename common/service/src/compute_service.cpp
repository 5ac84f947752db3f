#include "seampath/service/compute_service.hpp"

#include <stdexcept>

namespace po = boost::program_options;

namespace seampath::service {

int run_compute_service(int argc, char** argv, std::string name, std::uint16_t default_port,
                        ComputeSetup setup) {
  ServiceSpec spec;
  spec.name = std::move(name);
  spec.default_port = default_port;
  spec.add_options = [](po::options_description& desc) {
    desc.add_options()
      ("artifacts-url", po::value<std::string>()->default_value(""), "orchestrator URL for artifacts")
      ("artifacts-dir", po::value<std::string>()->default_value(""), "local artifact directory (standalone)");
  };
  spec.setup = [setup](ServiceContext& ctx) {
    const auto& url = ctx.options["artifacts-url"].as<std::string>();
    const auto& dir = ctx.options["artifacts-dir"].as<std::string>();
    if (!url.empty() && !dir.empty()) {
      throw std::invalid_argument("give --artifacts-url or --artifacts-dir, not both");
    }
    if (setup) setup(ctx);
  };
  return run_service(argc, argv, spec);
}

}  // namespace seampath::service
