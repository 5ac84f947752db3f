// The Beast server in-process on an ephemeral port, called with http::Client: echo, request ids,
// per-route body limits, graceful drain on stop(), client read timeout and bearer tokens.
#include "seampath/http/server.hpp"

#include <atomic>
#include <future>
#include <regex>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "seampath/http/client.hpp"

namespace seampath::http {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

Response sleep_then(std::chrono::milliseconds d, std::atomic<bool>* entered = nullptr) {
  if (entered) *entered = true;
  std::this_thread::sleep_for(d);
  return text_response(200, "done after sleep", "text/plain");
}

// Runs a Server on its own thread for the lifetime of the object.
class TestServer {
 public:
  TestServer(const Router& router, ServerConfig config) : server_(prepare(std::move(config)), router, metrics_) {
    port_ = server_.listen();
    thread_ = std::thread([this] {
      server_.run();
      returned_ = true;
    });
  }
  ~TestServer() {
    server_.stop();
    if (thread_.joinable()) thread_.join();
  }
  Client client(ClientConfig c = {}) const { return Client(Url{"127.0.0.1", port_, ""}, c); }
  void stop() { server_.stop(); }
  // Waits for run() to return; false after `limit`.
  bool wait_returned(std::chrono::milliseconds limit) const {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!returned_ && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
    return returned_;
  }

 private:
  static ServerConfig prepare(ServerConfig c) {
    c.bind = "127.0.0.1";
    c.port = 0;
    c.io_threads = 2;
    c.workers = 4;
    c.access_log = false;
    return c;
  }
  Metrics metrics_;
  Server server_;
  std::uint16_t port_ = 0;
  std::atomic<bool> returned_{false};
  std::thread thread_;
};

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RouteOptions offloaded;
    offloaded.offload = true;
    router.add(Method::post, "/echo", [](Request& r) {
      Response res = text_response(200, r.body, std::string(r.headers.get("content-type").value_or("")));
      return res;
    }, offloaded);
    router.add(Method::get, "/slow", [this](Request&) { return sleep_then(300ms, &slow_entered); });
    router.add(Method::get, "/slower", [](Request&) { return sleep_then(500ms); });
    router.add(Method::get, "/hello", [](Request&) { return text_response(200, "hello", "text/plain"); });
    RouteOptions small;
    small.max_body_bytes = 16;
    router.add(Method::post, "/small", [](Request& r) { return text_response(200, r.body, "text/plain"); },
               small);
    router.add(Method::get, "/v1/secret", [](Request&) { return text_response(200, "secret", "text/plain"); });
    RouteOptions open;
    open.open = true;
    router.add(Method::get, "/v1/open", [](Request&) { return text_response(200, "open", "text/plain"); },
               open);
  }
  Router router;
  std::atomic<bool> slow_entered{false};
};

TEST_F(ServerTest, EchoRoundTrip) {
  TestServer s(router, {});
  Headers h;
  h.set("Content-Type", "application/octet-stream");
  std::string body(1 << 20, '\0');
  for (std::size_t i = 0; i < body.size(); ++i) body[i] = static_cast<char>(i * 31 % 251);
  auto res = s.client().request(Method::post, "/echo", body, h);
  ASSERT_TRUE(res) << res.error();
  EXPECT_EQ(res->status, 200u);
  EXPECT_EQ(res->headers.get("content-type"), "application/octet-stream");
  EXPECT_EQ(res->body.size(), body.size());
  EXPECT_TRUE(res->body == body);
  // A second request on a new connection works as well.
  auto again = s.client().request(Method::post, "/echo", "hi");
  ASSERT_TRUE(again) << again.error();
  EXPECT_EQ(again->body, "hi");
}

TEST_F(ServerTest, HeadOfGetRouteHasLengthButNoBody) {
  TestServer s(router, {});
  auto res = s.client().request(Method::head, "/hello");
  ASSERT_TRUE(res) << res.error();
  EXPECT_EQ(res->status, 200u);
  EXPECT_EQ(res->headers.get("content-length"), "5");
  EXPECT_EQ(res->body, "");
}

TEST_F(ServerTest, UnknownPathIs404Problem) {
  TestServer s(router, {});
  auto res = s.client().request(Method::get, "/nope");
  ASSERT_TRUE(res) << res.error();
  EXPECT_EQ(res->status, 404u);
  EXPECT_EQ(res->headers.get("content-type"), "application/problem+json");
}

TEST_F(ServerTest, RequestIdIsGeneratedWhenAbsent) {
  TestServer s(router, {});
  auto a = s.client().request(Method::get, "/hello");
  auto b = s.client().request(Method::get, "/hello");
  ASSERT_TRUE(a && b);
  const std::regex hex32("^[0-9a-f]{32}$");
  const std::string ida(a->headers.get("x-request-id").value_or(""));
  const std::string idb(b->headers.get("x-request-id").value_or(""));
  EXPECT_TRUE(std::regex_match(ida, hex32)) << ida;
  EXPECT_TRUE(std::regex_match(idb, hex32)) << idb;
  EXPECT_NE(ida, idb);
}

TEST_F(ServerTest, RequestIdIsEchoedWhenGiven) {
  TestServer s(router, {});
  Headers h;
  h.set("X-Request-Id", "trace-abc-123");
  auto res = s.client().request(Method::get, "/hello", "", h);
  ASSERT_TRUE(res) << res.error();
  EXPECT_EQ(res->headers.get("x-request-id"), "trace-abc-123");
}

TEST_F(ServerTest, BodyOverRouteLimitIs413Problem) {
  TestServer s(router, {});
  auto at_limit = s.client().request(Method::post, "/small", std::string(16, 'a'));
  ASSERT_TRUE(at_limit) << at_limit.error();
  EXPECT_EQ(at_limit->status, 200u);
  EXPECT_EQ(at_limit->body, std::string(16, 'a'));

  auto over = s.client().request(Method::post, "/small", std::string(17, 'a'));
  ASSERT_TRUE(over) << over.error();
  EXPECT_EQ(over->status, 413u);
  EXPECT_EQ(over->headers.get("content-type"), "application/problem+json");
  EXPECT_EQ(json::parse(over->body).at("status"), 413);
}

TEST_F(ServerTest, StopDrainsTheRequestInFlight) {
  TestServer s(router, {});
  auto pending = std::async(std::launch::async, [&] { return s.client().request(Method::get, "/slow"); });
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!slow_entered && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(2ms);
  ASSERT_TRUE(slow_entered) << "the /slow handler never started";
  const auto stopped_at = std::chrono::steady_clock::now();
  s.stop();
  ASSERT_TRUE(s.wait_returned(5s)) << "run() did not return after stop()";
  // run() waited for the in-flight handler (300 ms) rather than dropping it.
  EXPECT_GE(std::chrono::steady_clock::now() - stopped_at, 150ms);
  ASSERT_EQ(pending.wait_for(2s), std::future_status::ready);
  auto res = pending.get();
  ASSERT_TRUE(res) << res.error();
  EXPECT_EQ(res->status, 200u);
  EXPECT_EQ(res->body, "done after sleep");
  // The listener is closed now.
  ClientConfig quick;
  quick.connect_timeout = 500ms;
  quick.read_timeout = 500ms;
  EXPECT_FALSE(s.client(quick).request(Method::get, "/hello"));
}

TEST_F(ServerTest, ClientReadTimeoutGivesAnErrorNotAHang) {
  TestServer s(router, {});
  ClientConfig c;
  c.read_timeout = 100ms;
  const auto start = std::chrono::steady_clock::now();
  auto res = s.client(c).request(Method::get, "/slower");
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_FALSE(res) << "got status " << res->status;
  EXPECT_LT(took, 400ms);
}

TEST_F(ServerTest, TokensGuardV1Routes) {
  ServerConfig config;
  config.tokens = {"tok-one", "tok-two"};
  TestServer s(router, config);
  auto anon = s.client().request(Method::get, "/v1/secret");
  ASSERT_TRUE(anon) << anon.error();
  EXPECT_EQ(anon->status, 401u);
  EXPECT_EQ(anon->headers.get("www-authenticate"), "Bearer");
  EXPECT_EQ(anon->headers.get("content-type"), "application/problem+json");
  EXPECT_EQ(json::parse(anon->body).at("status"), 401);
  EXPECT_NE(anon->body, "secret");

  Headers wrong;
  wrong.set("Authorization", "Bearer tok-three");
  auto bad = s.client().request(Method::get, "/v1/secret", "", wrong);
  ASSERT_TRUE(bad) << bad.error();
  EXPECT_EQ(bad->status, 401u);

  Headers right;
  right.set("Authorization", "Bearer tok-two");
  auto ok = s.client().request(Method::get, "/v1/secret", "", right);
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_EQ(ok->status, 200u);
  EXPECT_EQ(ok->body, "secret");

  auto open = s.client().request(Method::get, "/v1/open");
  ASSERT_TRUE(open) << open.error();
  EXPECT_EQ(open->status, 200u);
  auto outside = s.client().request(Method::get, "/hello");  // not under /v1
  ASSERT_TRUE(outside) << outside.error();
  EXPECT_EQ(outside->status, 200u);
}

TEST_F(ServerTest, TokensCannotBeBypassedWithADoubleSlash) {
  ServerConfig config;
  config.tokens = {"tok-one"};
  TestServer s(router, config);
  auto res = s.client().request(Method::get, "//v1/secret");
  ASSERT_TRUE(res) << res.error();
  EXPECT_NE(res->status, 200u);
  EXPECT_NE(res->body, "secret");
}

}  // namespace
}  // namespace seampath::http
