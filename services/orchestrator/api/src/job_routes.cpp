#include "seampath/orchestrator_api/job_routes.hpp"

#include <charconv>
#include <random>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "job_events.hpp"
#include "job_json.hpp"
#include "job_validation.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/orchestrator/job_plan.hpp"
#include "seampath/service/json_request.hpp"

namespace seampath::orchestrator_api {
namespace {

using namespace orchestrator;

std::string new_job_id() {
  thread_local std::mt19937_64 rng{std::random_device{}()};
  return fmt::format("{:016x}{:016x}", rng(), rng());
}

bool valid_job_id(std::string_view id) {
  return id.size() == 32 && id.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

http::Response store_failure(const std::string& message) {
  spdlog::error("job store: {}", message);
  return http::problem_response(500, "The job store failed.");
}

http::Response accepted(const JobRecord& job, bool replayed) {
  http::Response res = service::json_ok(202, {{"id", job.id}, {"state", to_string(job.state)}});
  res.headers.set("location", "/v1/jobs/" + job.id);
  if (replayed) res.headers.set("idempotent-replayed", "true");
  return res;
}

http::Response post_job(ArtifactStore& artifacts, JobRunner& runner, const JobRoutesConfig& config, http::Request& req) {
  auto body = service::parse_json_request(req, "job-request.schema.json");
  if (!body) return body.error();
  if (auto problems = check_job_request(*body, artifacts); !problems.empty()) {
    http::Problem p;
    p.status = 422;
    p.type = "urn:seampath:problem:validation";
    p.detail = fmt::format("The job cannot run: {} at '{}'.", problems.front().message, problems.front().pointer);
    p.errors = std::move(problems);
    return http::problem_response(p);
  }
  std::optional<std::string> key;
  if (auto header = req.headers.get("idempotency-key")) {
    if (header->empty() || header->size() > 255) {
      return http::problem_response(400, "The Idempotency-Key header must have 1 to 255 characters.");
    }
    key = std::string(*header);
  }
  auto submitted = runner.submit({new_job_id(), key, *body, plan_steps(*body)});
  if (!submitted) {
    if (submitted.error().kind == SubmitError::store) return store_failure(submitted.error().message);
    http::Response busy = http::problem_response(429, "The job queue is full; retry later.");
    busy.headers.set("retry-after", std::to_string(config.retry_after_s));
    return busy;
  }
  if (!submitted->created && submitted->job.request != *body) {
    // As the IETF Idempotency-Key draft asks: one key, one request.
    return http::problem_response(422, fmt::format("The Idempotency-Key '{}' was used for job {} with a different request.",
                                                   *key, submitted->job.id));
  }
  return accepted(submitted->job, !submitted->created);
}

http::Response get_job(JobStore& store, http::Request& req) {
  const std::string id(req.param("id"));
  auto job = valid_job_id(id) ? store.get(id) : StoreResult<std::optional<JobRecord>>(std::nullopt);
  if (!job) return store_failure(job.error());
  if (!*job) return http::problem_response(404, "No job " + id + ".");
  auto steps = store.steps(id);
  if (!steps) return store_failure(steps.error());
  return service::json_ok(200, job_json(**job, *steps));
}

// ISO-8601 UTC as stored ("2026-01-02T03:04:05.678Z"); a time without milliseconds gets ".000".
std::optional<std::string> normalise_since(std::string_view s) {
  auto digits = [&](std::size_t from, std::size_t n) {
    for (std::size_t i = from; i < from + n; ++i) {
      if (i >= s.size() || s[i] < '0' || s[i] > '9') return false;
    }
    return true;
  };
  const bool shape = s.size() >= 20 && digits(0, 4) && s[4] == '-' && digits(5, 2) && s[7] == '-' && digits(8, 2) &&
                     s[10] == 'T' && digits(11, 2) && s[13] == ':' && digits(14, 2) && s[16] == ':' && digits(17, 2);
  if (!shape) return std::nullopt;
  if (s.size() == 20 && s[19] == 'Z') return std::string(s.substr(0, 19)) + ".000Z";
  if (s.size() == 24 && s[19] == '.' && digits(20, 3) && s[23] == 'Z') return std::string(s);
  return std::nullopt;
}

http::Response list_jobs(JobStore& store, http::Request& req) {
  JobFilter filter;
  if (auto state = req.query_param("state")) {
    filter.state = job_state_from(*state);
    if (!filter.state) {
      return http::problem_response(400, fmt::format("Unknown state '{}'.", *state), {{"/state", "one of queued, running, succeeded, flagged, failed, cancelled"}});
    }
  }
  if (auto since = req.query_param("since")) {
    auto normal = normalise_since(*since);
    if (!normal) return http::problem_response(400, "since must be an ISO-8601 UTC time such as 2026-01-02T03:04:05Z.", {{"/since", "not an ISO-8601 UTC time"}});
    filter.since = *normal;
  }
  auto number = [&](std::string_view name, std::int64_t lo, std::int64_t hi, std::int64_t& out) {
    auto text = req.query_param(name);
    if (!text) return true;
    auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), out);
    return ec == std::errc{} && end == text->data() + text->size() && out >= lo && out <= hi;
  };
  std::int64_t limit = 50, cursor = 0;
  if (!number("limit", 1, 500, limit)) return http::problem_response(400, "limit must be an integer from 1 to 500.", {{"/limit", "1 to 500"}});
  if (!number("cursor", 1, INT64_MAX, cursor)) return http::problem_response(400, "cursor must be a next_cursor of an earlier page.", {{"/cursor", "not a cursor"}});
  filter.limit = static_cast<int>(limit);
  filter.before = cursor;
  auto page = store.list(filter);
  if (!page) return store_failure(page.error());
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& job : page->jobs) jobs.push_back(job_summary_json(job));
  nlohmann::json out = {{"jobs", std::move(jobs)}};
  if (page->next_cursor) out["next_cursor"] = std::to_string(page->next_cursor);
  return service::json_ok(200, out);
}

http::Response cancel_job(JobStore& store, JobRunner& runner, http::Request& req) {
  const std::string id(req.param("id"));
  if (!valid_job_id(id)) return http::problem_response(404, "No job " + id + ".");
  switch (runner.cancel(id)) {
    case CancelOutcome::not_found: return http::problem_response(404, "No job " + id + ".");
    case CancelOutcome::store_error: return store_failure("cancel of " + id);
    case CancelOutcome::already_final: {
      auto job = store.get(id);
      const std::string state = job && *job ? std::string(to_string((*job)->state)) : "final";
      return http::problem_response(409, fmt::format("Job {} has already finished ({}).", id, state));
    }
    case CancelOutcome::cancelled:
    case CancelOutcome::requested: break;
  }
  auto job = store.get(id);
  if (!job || !*job) return store_failure("job vanished");
  return accepted(**job, false);
}

}  // namespace

void add_job_routes(http::Router& router, ArtifactStore& artifacts, JobStore& store, JobRunner& runner,
                    JobRoutesConfig config) {
  http::RouteOptions submit;
  submit.max_body_bytes = 16 << 20;  // 10,000 rays and 64 scans fit well within
  submit.roles = {"operator"};
  router.add(http::Method::post, "/v1/jobs",
             [&artifacts, &runner, config](http::Request& req) { return post_job(artifacts, runner, config, req); }, submit);
  router.add(http::Method::get, "/v1/jobs", [&store](http::Request& req) { return list_jobs(store, req); });
  router.add(http::Method::get, "/v1/jobs/{id}", [&store](http::Request& req) { return get_job(store, req); });
  http::RouteOptions cancel;
  cancel.roles = {"operator"};
  router.add(http::Method::post, "/v1/jobs/{id}/cancel",
             [&store, &runner](http::Request& req) { return cancel_job(store, runner, req); }, cancel);
  add_job_events_route(router, store, config);
}

}  // namespace seampath::orchestrator_api
