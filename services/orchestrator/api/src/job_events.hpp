#pragma once
// GET /v1/jobs/{id}/events: the job's state and step transitions as server-sent events.
//
// The HTTP layer writes each response in one piece (no chunked streaming), so the stream is
// served in long-poll form, which EventSource handles as it is: a request returns the events
// after Last-Event-ID (or ?after=) at once, or waits up to events_wait for the next one, and
// the body starts with `retry: 1000` so the client reconnects with the last id it saw. Once the
// job has finished and every event was delivered the answer is 204, which tells EventSource to
// stop. Waiting requests hold a worker, so at most max_event_waiters wait; others answer at once.
#include "seampath/orchestrator_api/job_routes.hpp"

namespace seampath::orchestrator_api {

void add_job_events_route(http::Router& router, orchestrator::JobStore& store, const JobRoutesConfig& config);

}  // namespace seampath::orchestrator_api
