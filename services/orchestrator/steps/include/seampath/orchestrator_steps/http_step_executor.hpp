#pragma once
// The StepExecutor of the running orchestrator: each job step is one HTTP call to a service.
#include <chrono>
#include <memory>
#include <string>

#include <tl/expected.hpp>

#include "seampath/orchestrator/job_engine.hpp"

namespace seampath::orchestrator_steps {

struct ServiceUrls {
  std::string cad, scan, registration, exporter;
  std::chrono::milliseconds connect_timeout{2'000};
  std::chrono::milliseconds step_timeout{120'000};  // read timeout of one service call
  std::string token;  // bearer token sent to the services (when they have tokens configured)
};

// Fails on a malformed URL.
tl::expected<std::unique_ptr<orchestrator::StepExecutor>, std::string> make_http_step_executor(const ServiceUrls& urls);

}  // namespace seampath::orchestrator_steps
