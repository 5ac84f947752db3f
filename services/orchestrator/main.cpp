// seampath-orchestrator: artifact store and job sequencing (DESIGN.md §5, default port 8080).
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>

#include "seampath/orchestrator/artifact_store.hpp"
#include "seampath/orchestrator/job_engine.hpp"
#include "seampath/orchestrator/job_runner.hpp"
#include "seampath/orchestrator/job_store.hpp"
#include "seampath/orchestrator_api/artifact_routes.hpp"
#include "seampath/orchestrator_api/hmi_routes.hpp"
#include "seampath/orchestrator_api/job_routes.hpp"
#include "seampath/orchestrator_steps/http_step_executor.hpp"
#include "seampath/service/service.hpp"

namespace po = boost::program_options;
namespace orch = seampath::orchestrator;

namespace {

// The orchestrator's own flags, bound by spec.add_options (po::notify fills them in); the
// durations are converted in spec.setup.
struct OrchestratorFlags {
  std::string data_dir;
  std::uint64_t max_artifact_bytes = 0;
  seampath::orchestrator_steps::ServiceUrls urls;  // cad, scan, registration, exporter, token
  unsigned step_timeout_ms = 0;
  orch::RunnerConfig runner;
  int step_attempts = 0;
  unsigned retry_backoff_ms = 0;
  unsigned events_wait_ms = 0;
};

}  // namespace

int main(int argc, char** argv) {
  // Declared in dependency order: they outlive the server, and the runner (which joins its
  // workers) goes first.
  std::optional<orch::ArtifactStore> store;
  std::unique_ptr<orch::JobStore> jobs;
  std::unique_ptr<orch::StepExecutor> executor;
  std::optional<orch::JobEngine> engine;
  std::optional<orch::JobRunner> runner;
  OrchestratorFlags flags;
  seampath::service::ServiceSpec spec;
  spec.name = "orchestrator";
  spec.default_port = 8080;
  spec.default_workers = 16;  // handlers mostly wait (SQLite, files, event long-polls), not compute
  spec.add_options = [&flags](po::options_description& desc) {
    auto& f = flags;
    desc.add_options()
      ("data-dir", po::value<std::string>(&f.data_dir)->default_value("./seampath-data"), "artifact blobs and the SQLite database")
      ("max-artifact-bytes", po::value<std::uint64_t>(&f.max_artifact_bytes)->default_value(1ull << 30), "largest artifact accepted")
      ("cad-url", po::value<std::string>(&f.urls.cad)->default_value("http://127.0.0.1:8081"), "cad service")
      ("scan-url", po::value<std::string>(&f.urls.scan)->default_value("http://127.0.0.1:8082"), "scan service")
      ("registration-url", po::value<std::string>(&f.urls.registration)->default_value("http://127.0.0.1:8083"), "registration service")
      ("export-url", po::value<std::string>(&f.urls.exporter)->default_value("http://127.0.0.1:8084"), "export service")
      ("service-token", po::value<std::string>(&f.urls.token)->default_value(""), "bearer token sent to the compute services (when they require one)")
      ("job-workers", po::value<unsigned>(&f.runner.workers)->default_value(2), "jobs run at once")
      ("job-queue", po::value<std::size_t>(&f.runner.max_queue)->default_value(64), "jobs waiting for a worker before 429")
      ("step-timeout-ms", po::value<unsigned>(&f.step_timeout_ms)->default_value(120'000), "read timeout of one service call")
      ("step-attempts", po::value<int>(&f.step_attempts)->default_value(4), "attempts per step on connection errors, timeouts and 5xx")
      ("retry-backoff-ms", po::value<unsigned>(&f.retry_backoff_ms)->default_value(250), "first retry delay, doubled per attempt (max 5 s)")
      ("events-wait-ms", po::value<unsigned>(&f.events_wait_ms)->default_value(15'000), "longest wait of GET /v1/jobs/{id}/events");
    seampath::orchestrator_api::add_hmi_options(desc);  // --hmi-dir
  };
  spec.setup = [&](seampath::service::ServiceContext& ctx) {
    const std::string& data_dir = flags.data_dir;
    auto opened = orch::ArtifactStore::open(data_dir, flags.max_artifact_bytes);
    if (!opened) throw std::runtime_error("artifact store: " + opened.error().message);
    store.emplace(std::move(*opened));
    auto job_store = orch::JobStore::open(std::filesystem::path(data_dir) / "seampath.db");
    if (!job_store) throw std::runtime_error(job_store.error());
    jobs = std::move(*job_store);

    seampath::orchestrator_steps::ServiceUrls urls = flags.urls;
    urls.step_timeout = std::chrono::milliseconds(flags.step_timeout_ms);
    auto made = seampath::orchestrator_steps::make_http_step_executor(urls);
    if (!made) throw std::invalid_argument(made.error());
    executor = std::move(*made);
    orch::RetryPolicy retry;
    retry.max_attempts = std::max(1, flags.step_attempts);
    retry.initial_backoff = std::chrono::milliseconds(flags.retry_backoff_ms);
    engine.emplace(*jobs, *executor, retry);
    runner.emplace(*jobs, *engine, flags.runner);

    seampath::orchestrator_api::add_artifact_routes(ctx.router, *store);
    seampath::orchestrator_api::add_hmi_routes(ctx.router, seampath::orchestrator_api::hmi_config(ctx.options));
    seampath::orchestrator_api::JobRoutesConfig routes;
    routes.events_wait = std::chrono::milliseconds(flags.events_wait_ms);
    seampath::orchestrator_api::add_job_routes(ctx.router, *store, *jobs, *runner, routes);
    if (auto resumed = runner->start(); !resumed) throw std::runtime_error(resumed.error());
  };
  const int rc = seampath::service::run_service(argc, argv, spec);
  // A job inside a long service call need not hold up the shutdown: its state is durable and
  // the next start resumes it (the call is repeated), so exit without waiting for it.
  if (runner && !runner->stop_for(std::chrono::seconds(5))) std::_Exit(rc);
  return rc;
}
