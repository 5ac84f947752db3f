// seampath-orchestrator: artifact store and job sequencing (DESIGN.md §5, default port 8080).
#include "seampath/service/service.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  seampath::service::ServiceSpec spec;
  spec.name = "orchestrator";
  spec.default_port = 8080;
  spec.add_options = [](po::options_description& desc) {
    desc.add_options()
      ("data-dir", po::value<std::string>()->default_value("./seampath-data"), "artifact blobs and the SQLite database")
      ("cad-url", po::value<std::string>()->default_value("http://127.0.0.1:8081"), "cad service")
      ("scan-url", po::value<std::string>()->default_value("http://127.0.0.1:8082"), "scan service")
      ("registration-url", po::value<std::string>()->default_value("http://127.0.0.1:8083"), "registration service")
      ("export-url", po::value<std::string>()->default_value("http://127.0.0.1:8084"), "export service");
  };
  return seampath::service::run_service(argc, argv, spec);
}
