#pragma once
// Asynchronous HTTP/1.1 server on Boost.Beast with C++20 coroutines: keep-alive, header/body
// limits, read and idle timeouts, a bounded worker pool for handlers, graceful shutdown.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "seampath/http/metrics.hpp"
#include "seampath/http/router.hpp"

namespace seampath::http {

struct ServerConfig {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 0;  // 0: ephemeral
  unsigned io_threads = 1;  // 0: one per core. One is fastest here: handlers that do real work run on the workers
  unsigned workers = 0;     // 0: one per core
  std::size_t max_queue = 256;  // handlers waiting for a worker beyond this get 503
  std::size_t max_header_bytes = 16 * 1024;
  std::size_t max_body_bytes = 256ull * 1024 * 1024;
  std::chrono::milliseconds read_timeout{30'000};   // whole request once its first byte came
  std::chrono::milliseconds idle_timeout{60'000};   // keep-alive wait for the next request
  std::chrono::milliseconds drain_timeout{30'000};  // in-flight requests at shutdown
  bool access_log = true;
  std::vector<std::string> tokens;  // non-empty: every non-open /v1 route needs a bearer token
  // Tokens with a role (--tokens-file): a route's RouteOptions::roles admits only those roles
  // (403 for another valid token); tokens of `tokens` hold every role. Non-empty: tokens required.
  std::map<std::string, std::string, std::less<>> token_roles;
};

class Server {
 public:
  Server(ServerConfig config, const Router& router, Metrics& metrics);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and listens; returns the bound port. Throws std::system_error when binding fails.
  std::uint16_t listen();
  // Serves until SIGINT/SIGTERM or stop(), then drains in-flight requests and returns.
  void run();
  // Thread-safe request to shut down gracefully.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seampath::http
