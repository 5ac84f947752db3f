#include "job_events.hpp"

#include <atomic>
#include <charconv>

#include <spdlog/spdlog.h>

#include "seampath/http/problem.hpp"

namespace seampath::orchestrator_api {
namespace {

using namespace orchestrator;

std::int64_t last_event_id(const http::Request& req) {
  auto text = req.headers.get("last-event-id");
  if (!text) text = req.query_param("after");
  std::int64_t seq = 0;
  if (text) std::from_chars(text->data(), text->data() + text->size(), seq);
  return seq < 0 ? 0 : seq;
}

std::string format_events(const std::vector<JobEvent>& events) {
  std::string out = "retry: 1000\n\n";
  for (const auto& e : events) {
    out += "id: " + std::to_string(e.seq) + "\nevent: " + e.type + "\ndata: " +
           e.data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n\n";
  }
  return out;
}

class EventsHandler {
 public:
  EventsHandler(JobStore& store, JobRoutesConfig config) : store_(store), config_(config) {}

  http::Response operator()(http::Request& req) {
    const std::string id(req.param("id"));
    const std::int64_t after = last_event_id(req);
    std::chrono::milliseconds wait = config_.events_wait;
    if (auto q = req.query_param("wait_ms")) {
      long long ms = 0;
      std::from_chars(q->data(), q->data() + q->size(), ms);
      wait = std::min(wait, std::chrono::milliseconds(std::max(0LL, ms)));
    }
    const auto deadline = std::chrono::steady_clock::now() + wait;
    const bool may_wait = waiters_.fetch_add(1) < config_.max_event_waiters;
    struct Leave {
      std::atomic<unsigned>& n;
      ~Leave() { --n; }
    } leave{waiters_};
    for (;;) {
      const std::uint64_t version = store_.version();  // before reading, so no change is missed
      auto job = store_.get(id);
      if (!job) return fail(job.error());
      if (!*job) return http::problem_response(404, "No job " + id + ".");
      auto events = store_.events_after(id, after);
      if (!events) return fail(events.error());
      const bool done = is_terminal((*job)->state);
      if (!events->empty() || done || !may_wait || std::chrono::steady_clock::now() >= deadline) {
        if (events->empty() && done) {
          http::Response end;
          end.status = 204;  // everything delivered: EventSource stops reconnecting
          return end;
        }
        http::Response res = http::text_response(200, format_events(*events), "text/event-stream");
        res.headers.set("cache-control", "no-cache");
        return res;
      }
      store_.wait_for_change(version, deadline);
    }
  }

 private:
  static http::Response fail(const std::string& message) {
    spdlog::error("job store: {}", message);
    return http::problem_response(500, "The job store failed.");
  }
  JobStore& store_;
  JobRoutesConfig config_;
  std::atomic<unsigned> waiters_{0};
};

}  // namespace

void add_job_events_route(http::Router& router, JobStore& store, const JobRoutesConfig& config) {
  auto handler = std::make_shared<EventsHandler>(store, config);
  router.add(http::Method::get, "/v1/jobs/{id}/events", [handler](http::Request& req) { return (*handler)(req); });
}

}  // namespace seampath::orchestrator_api
