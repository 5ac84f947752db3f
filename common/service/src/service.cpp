#include "seampath/service/service.hpp"

#include <cstdio>
#include <iostream>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "seampath/http/server.hpp"
#include "seampath/json/schema.hpp"
#include "seampath/memory/keep_freed_memory.hpp"
#include "seampath/service/json_request.hpp"
#include "seampath/service/token_file.hpp"

namespace po = boost::program_options;

namespace seampath::service {
namespace {

// spdlog flag %* → the current request id, so every log line of a handler can be traced.
class RequestIdFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg&, const std::tm&, spdlog::memory_buf_t& dest) override {
    std::string_view id = http::current_request_id();
    if (id.empty()) id = "-";
    dest.append(id.data(), id.data() + id.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<RequestIdFlag>(); }
};

void setup_logging(const std::string& service, const std::string& level) {
  auto logger = spdlog::stderr_logger_mt(service);
  auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
  formatter->add_flag<RequestIdFlag>('*').set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %l " + service + " [%*] %v");
  logger->set_formatter(std::move(formatter));
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

std::vector<std::string> split_tokens(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t comma = list.find(',', start);
    if (comma == std::string::npos) comma = list.size();
    if (comma > start) out.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

// The shared flags, each bound to what it sets (po::notify fills them in); the durations and
// the token list are converted once parsed.
struct SharedFlags {
  http::ServerConfig server;  // bind, port, threads, queue, limits, access log
  unsigned read_timeout_ms = 0;
  unsigned idle_timeout_ms = 0;
  unsigned drain_timeout_ms = 0;
  std::string log_level;
  std::size_t keep_freed_mib = 0;
  std::string tokens;
  std::string tokens_file;
};

void add_shared_routes(http::Router& router, const std::string& name, http::Metrics& metrics) {
  http::RouteOptions cheap;
  cheap.offload = false;
  cheap.open = true;
  const std::string health = nlohmann::json{{"status", "ok"}, {"service", name}, {"version", version()}}.dump();
  router.add(http::Method::get, "/healthz",
             [health](http::Request&) { return http::json_response(200, health); }, cheap);
  router.add(http::Method::get, "/metrics", [&metrics](http::Request&) {
    return http::text_response(200, metrics.render(), "text/plain; version=0.0.4; charset=utf-8");
  }, cheap);
  const std::string openapi = json::bundled_openapi(name).dump();
  router.add(http::Method::get, "/openapi.json",
             [openapi](http::Request&) { return http::json_response(200, openapi); }, cheap);
}

}  // namespace

std::string env_name(std::string_view flag) {
  std::string out = "SEAMPATH_";
  for (char c : flag) out += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view version() { return SEAMPATH_VERSION; }

int run_service(int argc, char** argv, const ServiceSpec& spec) {
  po::options_description desc("seampath-" + spec.name + " options (each also as SEAMPATH_<FLAG>)");
  http::ServerConfig defaults;
  SharedFlags flags;
  http::ServerConfig& server = flags.server;
  // clang-format off
  desc.add_options()
    ("help", "print the options and exit")
    ("bind", po::value<std::string>(&server.bind)->default_value(defaults.bind), "address to listen on")
    ("port", po::value<std::uint16_t>(&server.port)->default_value(spec.default_port), "port; 0 = ephemeral")
    ("io-threads", po::value<unsigned>(&server.io_threads)->default_value(1), "I/O threads; 0 = one per core")
    ("workers", po::value<unsigned>(&server.workers)->default_value(spec.default_workers), "handler worker threads; 0 = one per core")
    ("max-queue", po::value<std::size_t>(&server.max_queue)->default_value(defaults.max_queue), "handlers waiting beyond the workers before 503")
    ("max-body-bytes", po::value<std::size_t>(&server.max_body_bytes)->default_value(defaults.max_body_bytes), "default request body limit")
    ("max-header-bytes", po::value<std::size_t>(&server.max_header_bytes)->default_value(defaults.max_header_bytes), "request header limit")
    ("read-timeout-ms", po::value<unsigned>(&flags.read_timeout_ms)->default_value(30'000), "time to receive a whole request")
    ("idle-timeout-ms", po::value<unsigned>(&flags.idle_timeout_ms)->default_value(60'000), "keep-alive idle time")
    ("drain-timeout-ms", po::value<unsigned>(&flags.drain_timeout_ms)->default_value(30'000), "time for in-flight requests at shutdown")
    ("access-log", po::value<bool>(&server.access_log)->default_value(true), "one JSON line per request on stderr")
    ("log-level", po::value<std::string>(&flags.log_level)->default_value("info"), "trace, debug, info, warn, error")
    ("keep-freed-mib", po::value<std::size_t>(&flags.keep_freed_mib)->default_value(1024), "freed heap memory kept for the next request instead of returned to the kernel (page faults are dear); 0 = the C library's default")
    ("tokens", po::value<std::string>(&flags.tokens)->default_value(""), "comma-separated bearer tokens; empty = open API")
    ("tokens-file", po::value<std::string>(&flags.tokens_file)->default_value(""), "bearer tokens with roles (operator, viewer): JSON {token: role} or lines 'token role'");
  // clang-format on
  if (spec.add_options) spec.add_options(desc);

  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    // The environment fills in what the command line left unset.
    po::store(po::parse_environment(desc, [&desc](const std::string& var) -> std::string {
                if (!var.starts_with("SEAMPATH_")) return "";
                for (const auto& opt : desc.options()) {
                  if (env_name(opt->long_name()) == var) return opt->long_name();
                }
                return "";
              }), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "seampath-" << spec.name << ": " << e.what() << "\n" << desc << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }

  setup_logging(spec.name, flags.log_level);
  if (!memory::keep_freed_memory(flags.keep_freed_mib << 20))
    spdlog::warn("the C library refused the allocator policy (--keep-freed-mib); freed memory goes back to the kernel");
  http::ServerConfig config = std::move(flags.server);
  config.read_timeout = std::chrono::milliseconds(flags.read_timeout_ms);
  config.idle_timeout = std::chrono::milliseconds(flags.idle_timeout_ms);
  config.drain_timeout = std::chrono::milliseconds(flags.drain_timeout_ms);
  config.tokens = split_tokens(flags.tokens);
  if (const auto& file = flags.tokens_file; !file.empty()) {
    auto roles = load_token_roles(file);
    if (!roles) {
      spdlog::critical("--tokens-file: {}", roles.error());
      return 2;
    }
    config.token_roles = std::move(*roles);
  }

  try {
    http::Router router;
    http::Metrics metrics;
    add_shared_routes(router, spec.name, metrics);
    ServiceContext ctx{spec.name, router, vm};
    if (spec.setup) spec.setup(ctx);

    http::Server server(config, router, metrics);
    const std::uint16_t port = server.listen();
    std::printf("listening on %s:%u\n", config.bind.c_str(), static_cast<unsigned>(port));
    std::fflush(stdout);
    spdlog::info("seampath-{} {} listening on {}:{}{}", spec.name, version(), config.bind, port,
                 config.tokens.empty() && config.token_roles.empty() ? " (no tokens: API open)" : "");
    server.run();
    spdlog::info("stopped");
  } catch (const std::exception& e) {
    spdlog::critical("start-up failed: {}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace seampath::service
