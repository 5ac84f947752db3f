#pragma once
// HTTP shell of the jobs (DESIGN.md §5, issue 7): POST /v1/jobs, GET /v1/jobs, GET /v1/jobs/{id},
// GET /v1/jobs/{id}/events (server-sent events, long-poll form), POST /v1/jobs/{id}/cancel.
#include <chrono>

#include "seampath/http/router.hpp"
#include "seampath/orchestrator/artifact_store.hpp"
#include "seampath/orchestrator/job_runner.hpp"
#include "seampath/orchestrator/job_store.hpp"

namespace seampath::orchestrator_api {

struct JobRoutesConfig {
  std::chrono::milliseconds events_wait{15'000};  // longest an events request waits for news
  unsigned max_event_waiters = 4;                 // beyond: answer at once (workers stay free)
  unsigned retry_after_s = 2;                     // Retry-After of a 429 (queue full)
};

// Everything passed must outlive the router.
void add_job_routes(http::Router& router, orchestrator::ArtifactStore& artifacts, orchestrator::JobStore& store,
                    orchestrator::JobRunner& runner, JobRoutesConfig config = {});

}  // namespace seampath::orchestrator_api
