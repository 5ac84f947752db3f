#pragma once
// The main loop shared by every service binary: options (flags and SEAMPATH_* environment),
// logging, the shared endpoints (/healthz, /metrics, /openapi.json) and the HTTP server.
#include <cstdint>
#include <functional>
#include <string>

#include <boost/program_options.hpp>

#include "seampath/http/router.hpp"

namespace seampath::service {

struct ServiceContext {
  std::string name;
  http::Router& router;
  const boost::program_options::variables_map& options;
};

struct ServiceSpec {
  std::string name;  // "cad" → binary seampath-cad, OpenAPI proto-json/openapi/cad.openapi.json
  std::uint16_t default_port = 0;
  unsigned default_workers = 0;  // --workers default; 0 = one per core
  // Service-specific flags; each is also read from SEAMPATH_<FLAG> in the environment.
  std::function<void(boost::program_options::options_description&)> add_options;
  // Registers the domain routes; may throw to abort start-up with a message.
  std::function<void(ServiceContext&)> setup;
};

// Parses options, serves until SIGINT/SIGTERM, returns the process exit code.
int run_service(int argc, char** argv, const ServiceSpec& spec);

// "artifacts-url" → "SEAMPATH_ARTIFACTS_URL".
std::string env_name(std::string_view flag);

// The version reported by /healthz (the CMake project version).
std::string_view version();

}  // namespace seampath::service
