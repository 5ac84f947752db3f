#include "seampath/http/client.hpp"

#include <charconv>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "beast_convert.hpp"

namespace seampath::http {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace bhttp = beast::http;
using tcp = asio::ip::tcp;

namespace {

// Runs one asynchronous operation to completion on a private io_context, so that the stream's
// expiry (connect/read timeout) applies; blocking calls would ignore it.
template <class Start>
beast::error_code run_op(asio::io_context& ioc, Start&& start) {
  beast::error_code result = asio::error::would_block;
  start([&result](beast::error_code ec, auto&&...) { result = ec; });
  ioc.restart();
  ioc.run();
  return result;
}

bhttp::verb to_verb(Method m) {
  switch (m) {
    case Method::get: return bhttp::verb::get;
    case Method::head: return bhttp::verb::head;
    case Method::post: return bhttp::verb::post;
    case Method::put: return bhttp::verb::put;
    case Method::patch: return bhttp::verb::patch;
    case Method::del: return bhttp::verb::delete_;
    case Method::options: return bhttp::verb::options;
    case Method::other: break;
  }
  return bhttp::verb::unknown;
}

}  // namespace

tl::expected<Url, std::string> parse_url(std::string_view url) {
  constexpr std::string_view scheme = "http://";
  if (!url.starts_with(scheme)) return tl::unexpected("only http:// URLs are supported: " + std::string(url));
  std::string_view rest = url.substr(scheme.size());
  std::size_t slash = rest.find('/');
  std::string_view authority = rest.substr(0, slash);
  Url out;
  if (slash != std::string_view::npos) out.base_path = std::string(rest.substr(slash));
  while (!out.base_path.empty() && out.base_path.back() == '/') out.base_path.pop_back();
  std::size_t colon = authority.rfind(':');
  if (colon != std::string_view::npos) {
    std::string_view port = authority.substr(colon + 1);
    unsigned value = 0;
    auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (ec != std::errc{} || end != port.data() + port.size() || value == 0 || value > 65535) {
      return tl::unexpected("invalid port in URL: " + std::string(url));
    }
    out.port = static_cast<std::uint16_t>(value);
    authority = authority.substr(0, colon);
  }
  if (authority.empty()) return tl::unexpected("missing host in URL: " + std::string(url));
  out.host = std::string(authority);
  return out;
}

Client::Client(Url base, ClientConfig config) : base_(std::move(base)), config_(config) {}

tl::expected<ClientResponse, std::string> Client::request(Method method, std::string_view target,
                                                          std::string body,
                                                          const Headers& headers) const {
  asio::io_context ioc;
  tcp::resolver resolver(ioc);
  beast::error_code ec;
  auto endpoints = resolver.resolve(base_.host, std::to_string(base_.port), ec);
  if (ec) return tl::unexpected("cannot resolve " + base_.host + ": " + ec.message());

  beast::tcp_stream stream(ioc);
  stream.expires_after(config_.connect_timeout);
  ec = run_op(ioc, [&](auto handler) { stream.async_connect(endpoints, handler); });
  const std::string where = base_.host + ":" + std::to_string(base_.port);
  if (ec) return tl::unexpected("cannot connect to " + where + ": " + ec.message());
  stream.socket().set_option(tcp::no_delay(true), ec);

  bhttp::request<bhttp::string_body> req{to_verb(method), base_.base_path + std::string(target), 11};
  req.set(bhttp::field::host, where);
  req.set(bhttp::field::user_agent, "seampath");
  detail::copy_headers(headers, req);
  req.body() = std::move(body);
  req.prepare_payload();

  stream.expires_after(config_.read_timeout);
  const beast::error_code write_ec = run_op(ioc, [&](auto handler) { bhttp::async_write(stream, req, handler); });
  // A server may answer early (413) and stop reading; its response is still worth reading.

  beast::flat_buffer buffer;
  bhttp::response_parser<bhttp::string_body> parser;
  parser.body_limit(config_.max_response_bytes);
  parser.skip(method == Method::head);
  ec = run_op(ioc, [&](auto handler) { bhttp::async_read(stream, buffer, parser, handler); });
  if (ec && write_ec) return tl::unexpected("sending to " + where + " failed: " + write_ec.message());
  if (ec) return tl::unexpected("reading the response from " + where + " failed: " + ec.message());

  ClientResponse out;
  out.status = parser.get().result_int();
  out.headers = detail::to_headers(parser.get());
  out.body = std::move(parser.get().body());
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return out;
}

}  // namespace seampath::http
