#pragma once
// Per-connection state and small per-request helpers of the server (server.cpp).
#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <string>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "seampath/http/message.hpp"

namespace seampath::http::detail {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;

// Everything here is touched only on the connection's strand.
struct Connection : std::enable_shared_from_this<Connection> {
  explicit Connection(tcp::socket s) : stream(std::move(s)), timer(stream.get_executor()) {}
  beast::tcp_stream stream;
  asio::steady_timer timer;
  bool busy = false;
  bool timed_out = false;

  // Our own deadline rather than tcp_stream's expiry: that one closes the socket, and a
  // stalled request should still get its 408 before the connection closes.
  void arm(std::chrono::milliseconds timeout) {
    timed_out = false;
    timer.expires_after(timeout);
    timer.async_wait([weak = weak_from_this()](beast::error_code ec) {
      auto self = weak.lock();
      if (ec || !self) return;
      self->timed_out = true;
      beast::error_code ignored;
      self->stream.socket().cancel(ignored);
    });
  }
  void disarm() { timer.cancel(); }
};

inline constexpr std::size_t kMaxLingerBytes = 16u << 20;

inline std::string new_request_id() {
  thread_local std::mt19937_64 rng{std::random_device{}()};
  return fmt::format("{:016x}{:016x}", rng(), rng());
}

// A client-supplied id is kept when it is short and printable, so it can be traced across services.
inline std::string request_id_from(const Headers& h) {
  if (auto id = h.get("x-request-id"); id && !id->empty() && id->size() <= 128) {
    bool printable = std::all_of(id->begin(), id->end(), [](char c) { return c > 32 && c < 127; });
    if (printable) return std::string(*id);
  }
  return new_request_id();
}

inline bool has_body(const bhttp::request_parser<bhttp::empty_body>& p) {
  return p.chunked() || (p.content_length() && *p.content_length() > 0);
}

inline std::shared_ptr<spdlog::logger> access_logger() {
  static auto logger = [] {
    auto l = spdlog::get("access");
    if (!l) l = spdlog::stderr_logger_mt("access");
    l->set_pattern("%v");
    return l;
  }();
  return logger;
}

}  // namespace seampath::http::detail
