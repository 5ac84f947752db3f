#pragma once
// The web HMI (issue 8) as served by the orchestrator: its bundled static files at `/` and
// `/assets/{file}` from --hmi-dir, and the /v1/hmi/meshes… routes that forward mesh loading,
// picking and path frames to the cad service (--cad-url), so the browser talks to one origin
// and only to the orchestrator's public /v1 API.
#include <filesystem>
#include <string>

#include "seampath/http/router.hpp"

namespace boost::program_options {
class options_description;
class variables_map;
}  // namespace boost::program_options

namespace seampath::orchestrator_api {

struct HmiConfig {
  std::filesystem::path dir;  // the bundle (index.html, assets/); empty: no static files
  std::string cad_url;        // where the proxy routes forward to; empty: no proxy routes
};

// --hmi-dir (default: the bundle this build produces, when it was configured with Node.js).
void add_hmi_options(boost::program_options::options_description& desc);
// Reads --hmi-dir and --cad-url. Throws when --hmi-dir was given but holds no index.html; the
// default dir missing only logs a warning (a build without Node.js serves the API alone).
HmiConfig hmi_config(const boost::program_options::variables_map& options);
void add_hmi_routes(http::Router& router, const HmiConfig& config);

}  // namespace seampath::orchestrator_api
