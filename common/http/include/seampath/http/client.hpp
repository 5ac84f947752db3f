#pragma once
// Blocking HTTP/1.1 client with connect and read timeouts, for service-to-service calls.
#include <chrono>
#include <cstdint>
#include <string>

#include <tl/expected.hpp>

#include "seampath/http/message.hpp"

namespace seampath::http {

struct Url {
  std::string host;
  std::uint16_t port = 80;
  std::string base_path;  // without trailing slash
};
tl::expected<Url, std::string> parse_url(std::string_view url);  // http:// only

struct ClientConfig {
  std::chrono::milliseconds connect_timeout{5'000};
  std::chrono::milliseconds read_timeout{60'000};
  std::size_t max_response_bytes = 512ull * 1024 * 1024;
};

struct ClientResponse {
  unsigned status = 0;
  Headers headers;
  std::string body;
};

class Client {
 public:
  explicit Client(Url base, ClientConfig config = {});
  // target is appended to the base path ("/v1/artifacts").
  tl::expected<ClientResponse, std::string> request(Method method, std::string_view target,
                                                    std::string body = {},
                                                    const Headers& headers = {}) const;

 private:
  Url base_;
  ClientConfig config_;
};

}  // namespace seampath::http
