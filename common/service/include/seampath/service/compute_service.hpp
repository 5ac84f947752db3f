#pragma once
// A compute service (cad, scan, registration, export): the shared main loop plus the artifact
// wiring of DESIGN.md §1 (--artifacts-url to the orchestrator, or --artifacts-dir on its own).
#include <cstdint>
#include <functional>
#include <string>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/service/service.hpp"

namespace seampath::service {

// The artifact client lives as long as the service; handlers may keep a reference to it.
using ComputeSetup = std::function<void(ServiceContext&, artifacts::ArtifactClient&)>;

// Service-specific flags, added to the shared ones (each also read from SEAMPATH_<FLAG>).
using ComputeOptions = std::function<void(boost::program_options::options_description&)>;

int run_compute_service(int argc, char** argv, std::string name, std::uint16_t default_port,
                        ComputeOptions extra_options, ComputeSetup setup);

}  // namespace seampath::service
