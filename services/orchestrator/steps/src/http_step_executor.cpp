#include "seampath/orchestrator_steps/http_step_executor.hpp"

#include "steps.hpp"

namespace seampath::orchestrator_steps {
namespace {

using orchestrator::StepOutcome;

class HttpStepExecutor final : public orchestrator::StepExecutor {
 public:
  HttpStepExecutor(Service cad, Service scan, Service registration, Service exporter)
      : cad_(std::move(cad)), scan_(std::move(scan)), registration_(std::move(registration)), exporter_(std::move(exporter)) {}

  StepOutcome run(std::string_view step, const orchestrator::StepContext& ctx) override {
    set_call_request_id(ctx.job_id + "." + std::string(step));
    if (step == "load_mesh") return load_mesh(cad_, ctx);
    if (step == "load_scan_mesh") return load_scan_mesh(cad_, ctx);
    if (step == "path") return make_path(cad_, ctx);
    if (step == "visible") return visible(cad_, ctx);
    if (int i = orchestrator::scan_index(step); i >= 0) return scan(scan_, ctx, i);
    if (step == "merge") return merge(scan_, ctx);
    if (step == "verify") return verify(registration_, ctx);
    if (step == "export") return export_programs(exporter_, ctx);
    return tl::make_unexpected(input_failure("orchestrator", "unknown step " + std::string(step)));
  }

 private:
  Service cad_, scan_, registration_, exporter_;
};

}  // namespace

tl::expected<std::unique_ptr<orchestrator::StepExecutor>, std::string> make_http_step_executor(const ServiceUrls& urls) {
  http::ClientConfig config;
  config.connect_timeout = urls.connect_timeout;
  config.read_timeout = urls.step_timeout;
  auto service = [&](std::string name, const std::string& url) -> tl::expected<Service, std::string> {
    auto parsed = http::parse_url(url);
    if (!parsed) return tl::make_unexpected(name + " URL: " + parsed.error());
    return Service{std::move(name), url, http::Client(*parsed, config), urls.token};
  };
  auto cad = service("cad", urls.cad);
  auto scan = service("scan", urls.scan);
  auto registration = service("registration", urls.registration);
  auto exporter = service("export", urls.exporter);
  for (const auto* s : {&cad, &scan, &registration, &exporter}) {
    if (!*s) return tl::make_unexpected(s->error());
  }
  return std::unique_ptr<orchestrator::StepExecutor>(
      std::make_unique<HttpStepExecutor>(std::move(*cad), std::move(*scan), std::move(*registration), std::move(*exporter)));
}

}  // namespace seampath::orchestrator_steps
