#include "seampath/orchestrator_api/hmi_routes.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include <boost/program_options.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "seampath/http/client.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/service/json_request.hpp"

#ifndef SEAMPATH_HMI_DEFAULT_DIR
#define SEAMPATH_HMI_DEFAULT_DIR ""
#endif

namespace seampath::orchestrator_api {
namespace fs = std::filesystem;
namespace po = boost::program_options;
namespace {

std::string_view content_type_of(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// One plain file name: the bundler's names are [A-Za-z0-9._-]; no dot files, no "..", no
// separators (a %2F decoded into the path never reaches here as one segment, but a "%2e%2e" does).
bool safe_name(std::string_view name) {
  if (name.empty() || name.size() > 255 || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

// The file under root, if it is a regular file whose real path (symlinks resolved) stays there.
std::optional<fs::path> resolve(const fs::path& root, const fs::path& relative) {
  std::error_code ec;
  const fs::path real = fs::canonical(root / relative, ec);
  if (ec || !fs::is_regular_file(real, ec)) return std::nullopt;
  auto [r, f] = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
  if (r != root.end()) return std::nullopt;
  return real;
}

http::Response not_found(const http::Request& req) { return http::problem_response(404, "No resource at " + req.path + "."); }

http::Response serve_file(const fs::path& root, const fs::path& relative, const http::Request& req) {
  auto file = resolve(root, relative);
  if (!file) return not_found(req);
  std::error_code ec;
  const auto size = fs::file_size(*file, ec);
  const auto mtime = fs::last_write_time(*file, ec).time_since_epoch().count();
  if (ec) return not_found(req);
  const std::string etag = fmt::format("\"{:x}-{:x}\"", size, static_cast<std::uint64_t>(mtime));
  http::Response res;
  // no-cache: a rebuilt bundle keeps its file names, so the browser must revalidate (ETag, 304).
  res.headers.set("cache-control", "no-cache");
  res.headers.set("etag", etag);
  res.headers.set("x-content-type-options", "nosniff");
  if (auto inm = req.headers.get("if-none-match"); inm && *inm == etag) {
    res.status = 304;
    return res;
  }
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) return http::problem_response(500, "The HMI file " + relative.string() + " could not be read.");
  res.headers.set("content-type", std::string(content_type_of(*file)));
  if (file->extension() == ".html") {
    // Everything comes from this origin (the bundle, the API); blob: for downloads and loaders.
    res.headers.set("content-security-policy",
                    "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; "
                    "connect-src 'self' blob:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'");
    res.headers.set("referrer-policy", "no-referrer");
  }
  res.body = std::move(bytes).str();
  return res;
}

// The proxy to the cad service. Mesh ids are the cad service's (`<hex>-<units>[-<format>][-at-<hex>]`);
// anything else is refused here rather than spliced into the upstream target.
bool valid_mesh_id(std::string_view id) {
  return !id.empty() && id.size() <= 200 && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

class CadProxy {
 public:
  explicit CadProxy(std::string url) : url_(std::move(url)), base_(http::parse_url(url_)) {
    if (!base_) throw std::runtime_error("--cad-url: " + base_.error());
  }

  http::Response forward(http::Method method, const std::string& target, const http::Request& req) const {
    if (method == http::Method::post && !service::is_json_media_type(req.headers.get("content-type").value_or(""))) {
      return http::problem_response(415, "Send JSON (Content-Type: application/json); upload mesh files to /v1/artifacts first.");
    }
    http::Headers headers;
    headers.set("accept", "application/json");
    if (method == http::Method::post) headers.set("content-type", "application/json");
    headers.set("x-request-id", req.request_id);
    http::ClientConfig config;
    config.connect_timeout = std::chrono::milliseconds(3'000);
    const auto res = http::Client(*base_, config).request(method, target, req.body, headers);
    if (!res) {
      spdlog::warn("hmi proxy: {} {}: {}", http::to_string(method), target, res.error());
      const bool timeout = res.error().find("timed out") != std::string::npos || res.error().find("timeout") != std::string::npos;
      return http::problem_response(timeout ? 504 : 502,
                                    fmt::format("The CAD service at {} {}; check that seampath-cad is running.", url_,
                                                timeout ? "did not answer in time" : "is not reachable"));
    }
    http::Response out;
    out.status = res->status;
    out.body = res->body;
    if (auto type = res->headers.get("content-type")) out.headers.set("content-type", std::string(*type));
    if (auto location = res->headers.get("location"); location && location->starts_with("/v1/meshes/")) {
      out.headers.set("location", "/v1/hmi" + std::string(location->substr(3)));
    }
    return out;
  }

 private:
  std::string url_;
  tl::expected<http::Url, std::string> base_;
};

}  // namespace

void add_hmi_options(po::options_description& desc) {
  desc.add_options()("hmi-dir", po::value<std::string>()->default_value(SEAMPATH_HMI_DEFAULT_DIR),
                     "the web HMI's bundled files, served at /; empty = no HMI");
}

HmiConfig hmi_config(const po::variables_map& options) {
  HmiConfig config;
  config.cad_url = options["cad-url"].as<std::string>();
  const std::string dir = options["hmi-dir"].as<std::string>();
  if (dir.empty()) return config;
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(dir) / "index.html", ec)) {
    if (!options["hmi-dir"].defaulted()) throw std::runtime_error("--hmi-dir " + dir + " holds no index.html");
    spdlog::warn("no web HMI: {} holds no index.html (build the seampath-hmi target)", dir);
    return config;
  }
  config.dir = fs::canonical(dir);
  return config;
}

void add_hmi_routes(http::Router& router, const HmiConfig& config) {
  if (!config.dir.empty()) {
    const fs::path root = config.dir;
    auto index = [root](http::Request& req) { return serve_file(root, "index.html", req); };
    router.add(http::Method::get, "/", index);
    router.add(http::Method::get, "/index.html", index);
    router.add(http::Method::get, "/assets/{file}", [root](http::Request& req) {
      const std::string name(req.param("file"));
      if (!safe_name(name)) return not_found(req);
      return serve_file(root, fs::path("assets") / name, req);
    });
    spdlog::info("web HMI served at / from {}", root.string());
  }
  if (config.cad_url.empty()) return;
  auto cad = std::make_shared<CadProxy>(config.cad_url);
  http::RouteOptions json;
  json.max_body_bytes = 32u << 20;  // 100,000 pick rays as JSON fit well within
  json.roles = {"operator"};        // setting up a job is the operator's; a viewer reads jobs
  router.add(http::Method::post, "/v1/hmi/meshes",
             [cad](http::Request& req) { return cad->forward(http::Method::post, "/v1/meshes", req); }, json);
  auto by_id = [cad](http::Method method, std::string suffix) {
    return [cad, method, suffix](http::Request& req) {
      const std::string id(req.param("mesh_id"));
      if (!valid_mesh_id(id)) return http::problem_response(404, "No mesh " + id + ".");
      return cad->forward(method, "/v1/meshes/" + id + suffix, req);
    };
  };
  router.add(http::Method::get, "/v1/hmi/meshes/{mesh_id}", by_id(http::Method::get, ""));
  router.add(http::Method::post, "/v1/hmi/meshes/{mesh_id}/pick", by_id(http::Method::post, "/pick"), json);
  router.add(http::Method::post, "/v1/hmi/meshes/{mesh_id}/path", by_id(http::Method::post, "/path"), json);
}

}  // namespace seampath::orchestrator_api
