#include "seampath/http/server.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "beast_convert.hpp"
#include "bearer_auth.hpp"
#include "connection.hpp"
#include "seampath/http/problem.hpp"
#include "sink_body.hpp"

namespace seampath::http {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;
using asio::awaitable;
using asio::use_awaitable;

using detail::access_logger;
using detail::Connection;
using detail::has_body;
using detail::kMaxLingerBytes;
using detail::request_id_from;

struct Server::Impl {
  Impl(ServerConfig c, const Router& r, Metrics& m)
      : config(std::move(c)),
        router(r),
        metrics(m),
        workers(config.workers ? config.workers : std::max(1u, std::thread::hardware_concurrency())),
        pool(workers),
        acceptor(ioc),
        signals(ioc, SIGINT, SIGTERM),
        drain_timer(ioc),
        auth(config.tokens, config.token_roles) {}

  ServerConfig config;
  const Router& router;
  Metrics& metrics;
  const unsigned workers;  // handler threads (declared before the pool it sizes)
  asio::io_context ioc;
  asio::thread_pool pool;
  tcp::acceptor acceptor;
  asio::signal_set signals;
  asio::steady_timer drain_timer;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> pending_jobs{0};
  std::mutex connections_mutex;
  std::set<std::shared_ptr<Connection>> connections;
  detail::BearerAuth auth;


  awaitable<void> accept_loop();
  awaitable<void> session(std::shared_ptr<Connection> conn);
  awaitable<Response> serve(Connection& conn, beast::flat_buffer& buffer,
                            bhttp::request_parser<bhttp::empty_body>& header, Request& req,
                            bool& close);
  void begin_shutdown();
  void poll_drain(std::chrono::steady_clock::time_point deadline);
  void log_access(const Request& req, const Response& res, std::size_t bytes, double seconds);
};

awaitable<void> Server::Impl::accept_loop() {
  while (!stopping) {
    beast::error_code ec;
    tcp::socket socket = co_await acceptor.async_accept(asio::make_strand(ioc),
                                                        asio::redirect_error(use_awaitable, ec));
    if (ec) {
      if (stopping || ec == asio::error::operation_aborted) co_return;
      spdlog::warn("accept failed: {}", ec.message());
      continue;
    }
    // Responses go out in one write; Nagle's algorithm would only add a delayed-ACK wait.
    socket.set_option(tcp::no_delay(true), ec);
    auto conn = std::make_shared<Connection>(std::move(socket));
    {
      std::lock_guard lock(connections_mutex);
      connections.insert(conn);
    }
    asio::co_spawn(conn->stream.get_executor(), session(conn), [this, conn](std::exception_ptr e) {
      if (!e) return;
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& ex) {
        spdlog::warn("connection dropped: {}", ex.what());
      }
      std::lock_guard lock(connections_mutex);
      connections.erase(conn);
    });
  }
}

// Reads the body (buffered or streamed) and runs the handler; returns the response to write.
awaitable<Response> Server::Impl::serve(Connection& conn, beast::flat_buffer& buffer,
                                        bhttp::request_parser<bhttp::empty_body>& header,
                                        Request& req, bool& close) {
  const bool body_expected = has_body(header);
  RouteMatch m = router.match(req);
  if (!m.route) {
    close = body_expected;  // the unread body would corrupt the next request on this connection
    co_return router.handle(req);
  }
  const Route& route = *m.route;
  if (auto denied = auth.check(route, req)) {
    close = body_expected;
    co_return std::move(*denied);
  }
  const std::size_t limit = route.options.max_body_bytes ? route.options.max_body_bytes
                                                          : config.max_body_bytes;
  if (header.content_length() && *header.content_length() > limit) {
    close = true;
    co_return problem_response(413, fmt::format("The body of {} bytes exceeds the limit of {} bytes.",
                                                *header.content_length(), limit));
  }
  beast::error_code ec;
  conn.arm(config.read_timeout);
  if (body_expected) {
    if (auto expect = req.headers.get("expect"); expect && *expect == "100-continue") {
      bhttp::response<bhttp::empty_body> cont{bhttp::status::continue_, header.get().version()};
      co_await bhttp::async_write(conn.stream, cont, asio::redirect_error(use_awaitable, ec));
    }
  }
  // Beast reads at most the buffer's free capacity per call; a small buffer turns a 1 MB body
  // into a thousand reads (20 ms here). Room for 64 KiB reads, released after the request.
  if (body_expected) buffer.reserve(buffer.size() + 64 * 1024);
  if (route.options.sink) {
    req.sink = route.options.sink(req);
    if (!req.sink) {  // the factory refused the request up front; its handler says why
      close = body_expected;
      co_return Router::invoke(route, req);
    }
    bhttp::request_parser<detail::sink_body> body_parser{std::move(header)};
    body_parser.body_limit(limit);
    body_parser.get().body() = req.sink;
    co_await bhttp::async_read(conn.stream, buffer, body_parser, asio::redirect_error(use_awaitable, ec));
  } else {
    bhttp::request_parser<bhttp::string_body> body_parser{std::move(header)};
    body_parser.body_limit(limit);
    co_await bhttp::async_read(conn.stream, buffer, body_parser, asio::redirect_error(use_awaitable, ec));
    req.body = std::move(body_parser.get().body());
  }
  conn.disarm();
  if (ec && ec != detail::sink_aborted()) {
    close = true;
    if (ec == bhttp::error::body_limit) {
      co_return problem_response(413, fmt::format("The body exceeds the limit of {} bytes.", limit));
    }
    if (conn.timed_out) {
      co_return problem_response(408, "The request body did not arrive within the read timeout.");
    }
    co_return problem_response(400, "The request body is incomplete or malformed: " + ec.message() + ".");
  }
  if (ec) close = true;  // a sink stopped reading: the handler explains why, the rest is unread

  if (!route.options.offload) co_return Router::invoke(route, req);
  if (pending_jobs.load() >= workers + config.max_queue) {
    Response busy = problem_response(503, "All workers are busy; retry later.");
    busy.headers.set("retry-after", "1");
    co_return busy;
  }
  ++pending_jobs;
  Response res = co_await asio::co_spawn(
      pool, [&route, &req]() -> awaitable<Response> { co_return Router::invoke(route, req); },
      use_awaitable);
  --pending_jobs;
  co_return res;
}

awaitable<void> Server::Impl::session(std::shared_ptr<Connection> conn) {
  beast::flat_buffer buffer;
  while (!stopping) {
    bhttp::request_parser<bhttp::empty_body> header;
    header.header_limit(static_cast<std::uint32_t>(config.max_header_bytes));
    // The route's limit is applied once the route is known. (Not boost::none: Beast 1.74 compares
    // the content length against the optional, and every length is "greater" than none.)
    header.body_limit(std::numeric_limits<std::uint64_t>::max());
    conn->arm(config.idle_timeout);
    beast::error_code ec;
    co_await bhttp::async_read_header(conn->stream, buffer, header, asio::redirect_error(use_awaitable, ec));
    conn->disarm();
    if (ec) {
      spdlog::debug("connection: header read ended: {}", ec.message());
      if (ec == bhttp::error::header_limit || (ec != bhttp::error::end_of_stream &&
                                               ec != asio::error::operation_aborted &&
                                               ec != asio::error::eof && buffer.size() > 0)) {
        // A broken or oversized header still gets an answer before the connection closes.
        unsigned status = ec == bhttp::error::header_limit ? 431 : 400;
        Response res = problem_response(status, "The request header could not be read: " + ec.message() + ".");
        bhttp::response<bhttp::string_body> out{static_cast<bhttp::status>(res.status), 11};
        detail::copy_headers(res.headers, out);
        out.body() = std::move(res.body);
        out.keep_alive(false);
        out.prepare_payload();
        co_await bhttp::async_write(conn->stream, out, asio::redirect_error(use_awaitable, ec));
      }
      break;
    }
    conn->busy = true;
    const auto start = std::chrono::steady_clock::now();

    Request req;
    req.method = detail::from_verb(header.get().method());
    req.target = std::string(header.get().target());
    req.headers = detail::to_headers(header.get());
    req.request_id = request_id_from(req.headers);
    const unsigned version = header.get().version();
    const bool keep_alive = header.get().keep_alive();
    bool close = !keep_alive;

    Response res;
    if (!detail::split_target(req)) {
      req.route = "unmatched";
      close = true;
      res = problem_response(400, "The request target is not a valid path.");
    } else {
      res = co_await serve(*conn, buffer, header, req, close);
    }

    bhttp::response<bhttp::string_body> out{static_cast<bhttp::status>(res.status), version};
    detail::copy_headers(res.headers, out);
    out.set(bhttp::field::server, "seampath");
    out.set("X-Request-Id", req.request_id);
    const std::size_t bytes = res.body.size();
    if (req.method == Method::head) {
      // HEAD: the GET's length (or the one the handler set without reading the body), no body.
      if (!res.headers.get("content-length")) out.content_length(bytes);
    } else {
      out.body() = std::move(res.body);
      out.prepare_payload();
    }
    close = close || res.close || stopping;
    out.keep_alive(!close);
    // Counted before the write, so that a client's next request already sees it in /metrics.
    log_access(req, res, bytes,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    conn->arm(config.read_timeout);  // a client that does not read its response is dropped
    co_await bhttp::async_write(conn->stream, out, asio::redirect_error(use_awaitable, ec));
    conn->disarm();
    conn->busy = false;
    if (ec || close) break;
    if (buffer.capacity() > 64 * 1024 && buffer.size() == 0) buffer.shrink_to_fit();
  }
  // Lingering close: discard what the client still sends (an unread body after an early 413),
  // so that closing does not reset the connection before the client has read the response.
  beast::error_code ignored;
  conn->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
  conn->arm(std::chrono::milliseconds(1000));
  std::array<char, 16384> discard;
  for (std::size_t drained = 0; drained < kMaxLingerBytes;) {
    beast::error_code rec;
    drained += co_await conn->stream.async_read_some(asio::buffer(discard), asio::redirect_error(use_awaitable, rec));
    if (rec) break;
  }
  conn->disarm();
  conn->stream.close();
  std::lock_guard lock(connections_mutex);
  connections.erase(conn);
}

void Server::Impl::log_access(const Request& req, const Response& res, std::size_t bytes, double seconds) {
  metrics.observe(to_string(req.method), req.route.empty() ? "unmatched" : req.route, res.status, seconds);
  if (!config.access_log) return;
  nlohmann::json line = {{"msg", "request"},          {"request_id", req.request_id},
                         {"method", to_string(req.method)}, {"path", req.path},
                         {"route", req.route},        {"status", res.status},
                         {"bytes", bytes},            {"duration_ms", seconds * 1e3}};
  access_logger()->info(line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

void Server::Impl::begin_shutdown() {
  if (stopping.exchange(true)) return;
  spdlog::info("shutting down: draining in-flight requests");
  beast::error_code ec;
  acceptor.close(ec);
  signals.cancel(ec);
  {
    std::lock_guard lock(connections_mutex);
    for (const auto& conn : connections) {
      // Idle keep-alive connections close now; busy ones finish their response first.
      asio::post(conn->stream.get_executor(), [conn] {
        beast::error_code ignored;  // the connection may have closed meanwhile
        if (!conn->busy) conn->stream.socket().cancel(ignored);
      });
    }
  }
  poll_drain(std::chrono::steady_clock::now() + config.drain_timeout);
}

void Server::Impl::poll_drain(std::chrono::steady_clock::time_point deadline) {
  bool drained;
  {
    std::lock_guard lock(connections_mutex);
    drained = connections.empty();
  }
  if (drained || std::chrono::steady_clock::now() >= deadline) {
    if (!drained) spdlog::warn("drain timeout: closing connections that are still busy");
    ioc.stop();
    return;
  }
  drain_timer.expires_after(std::chrono::milliseconds(10));
  drain_timer.async_wait([this, deadline](beast::error_code) { poll_drain(deadline); });
}

Server::Server(ServerConfig config, const Router& router, Metrics& metrics)
    : impl_(std::make_unique<Impl>(std::move(config), router, metrics)) {}

Server::~Server() = default;

std::uint16_t Server::listen() {
  auto& a = impl_->acceptor;
  tcp::endpoint endpoint{asio::ip::make_address(impl_->config.bind), impl_->config.port};
  a.open(endpoint.protocol());
  a.set_option(asio::socket_base::reuse_address(true));
  a.bind(endpoint);
  a.listen(asio::socket_base::max_listen_connections);
  return a.local_endpoint().port();
}

void Server::run() {
  Impl& s = *impl_;
  s.signals.async_wait([&s](beast::error_code ec, int) {
    if (!ec) s.begin_shutdown();
  });
  asio::co_spawn(s.ioc, s.accept_loop(), asio::detached);
  unsigned threads = s.config.io_threads ? s.config.io_threads : std::max(1u, std::thread::hardware_concurrency());
  // A handler that throws must not take the process down: log it and keep serving.
  auto run_loop = [&s] {
    for (;;) {
      try {
        s.ioc.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("I/O handler failed: {}", e.what());
      }
    }
  };
  std::vector<std::thread> extra;
  for (unsigned i = 1; i < threads; ++i) extra.emplace_back(run_loop);
  run_loop();
  for (auto& t : extra) t.join();
  s.pool.stop();
  s.pool.join();
}

void Server::stop() {
  asio::post(impl_->ioc, [this] { impl_->begin_shutdown(); });
}

}  // namespace seampath::http
