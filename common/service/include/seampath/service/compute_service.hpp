#pragma once
// A compute service (cad, scan, registration, export): the shared main loop plus the artifact
// wiring of DESIGN.md §1 (--artifacts-url to the orchestrator, or --artifacts-dir on its own).
#include <cstdint>
#include <functional>
#include <string>

#include "seampath/service/service.hpp"

namespace seampath::service {

using ComputeSetup = std::function<void(ServiceContext&)>;

int run_compute_service(int argc, char** argv, std::string name, std::uint16_t default_port,
                        ComputeSetup setup);

}  // namespace seampath::service
