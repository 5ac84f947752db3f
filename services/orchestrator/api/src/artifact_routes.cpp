#include "seampath/orchestrator_api/artifact_routes.hpp"

#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "seampath/artifacts/error_status.hpp"
#include "seampath/http/byte_range.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/service/json_request.hpp"

namespace seampath::orchestrator_api {
namespace {

using orchestrator::ArtifactInfo;
using orchestrator::ArtifactStore;
using orchestrator::ArtifactUpload;

// Streams the request body into an upload; keeps the first failure for the handler to report.
class UploadSink final : public http::BodySink {
 public:
  explicit UploadSink(artifacts::Result<ArtifactUpload> upload) {
    if (upload) upload_.emplace(std::move(*upload));
    else error_ = upload.error();
  }
  bool write(std::string_view chunk) override {
    if (!upload_) return false;
    if (auto ok = upload_->write(chunk); !ok) {
      error_ = ok.error();
      upload_.reset();
      return false;
    }
    return true;
  }
  artifacts::Result<ArtifactInfo> commit() {
    if (!upload_) return tl::make_unexpected(*error_);
    return upload_->commit();
  }

 private:
  std::optional<ArtifactUpload> upload_;
  std::optional<artifacts::Error> error_;
};

// "type/subtype" with an optional parameter list; anything else is not a media type.
bool valid_media_type(std::string_view type) {
  std::string_view essence = type.substr(0, type.find(';'));
  const std::size_t slash = essence.find('/');
  if (slash == 0 || slash == std::string_view::npos || slash + 1 >= essence.size()) return false;
  return std::all_of(type.begin(), type.end(), [](char c) { return c >= 32 && c < 127; });
}

nlohmann::json to_json(const ArtifactInfo& info) {
  return {{"id", info.id.str()}, {"size", info.size}, {"media_type", info.media_type},
          {"created_at", info.created_at}};
}

http::Response post_artifact(http::Request& req) {
  auto* sink = dynamic_cast<UploadSink*>(req.sink.get());
  if (!sink) return http::problem_response(415, "The Content-Type is not a valid media type.");
  auto info = sink->commit();
  if (!info) return artifacts::problem_for(info.error());
  http::Response res = service::json_ok(201, to_json(*info));
  res.headers.set("location", "/v1/artifacts/" + info->id.str());
  return res;
}

http::Response get_artifact(const ArtifactStore& store, http::Request& req) {
  auto id = artifacts::ArtifactId::parse(req.param("id"));
  if (!id) return artifacts::problem_for(id.error());
  auto info = store.info(*id);
  if (!info) return artifacts::problem_for(info.error());

  const std::string etag = "\"" + id->hex() + "\"";
  http::Response res;
  res.headers.set("etag", etag);
  res.headers.set("accept-ranges", "bytes");
  res.headers.set("cache-control", "public, max-age=31536000, immutable");  // content-addressed
  if (auto inm = req.headers.get("if-none-match"); inm && (*inm == etag || *inm == "*")) {
    res.status = 304;
    return res;
  }
  res.headers.set("content-type", info->media_type);
  if (req.method == http::Method::head) {
    res.headers.set("content-length", std::to_string(info->size));
    return res;
  }
  http::RangeRequest range = http::parse_range(req.headers.get("range"), info->size);
  if (range.kind == http::RangeKind::unsatisfiable) {
    http::Response bad = http::problem_response(
        416, fmt::format("The range '{}' lies outside the {} bytes of the artifact.",
                         req.headers.get("range").value_or(""), info->size));
    bad.headers.set("content-range", fmt::format("bytes */{}", info->size));
    return bad;
  }
  auto bytes = range.kind == http::RangeKind::partial
                   ? store.read_range(*id, range.range.offset, range.range.length)
                   : store.read(*id);
  if (!bytes) return artifacts::problem_for(bytes.error());
  if (range.kind == http::RangeKind::partial) {
    res.status = 206;
    res.headers.set("content-range", fmt::format("bytes {}-{}/{}", range.range.offset,
                                                 range.range.offset + range.range.length - 1, info->size));
  }
  res.body = std::move(*bytes);
  return res;
}

http::Response stat_artifacts(const ArtifactStore& store, http::Request& req) {
  auto body = service::parse_json_request(req, "artifact-stat-request.schema.json");
  if (!body) return body.error();
  nlohmann::json out = nlohmann::json::array();
  for (const auto& text : (*body)["ids"]) {
    auto id = artifacts::ArtifactId::parse(text.get<std::string>());  // the schema checked the form
    auto info = id ? store.info(*id) : tl::make_unexpected(id.error());
    if (info) {
      nlohmann::json entry = to_json(*info);
      entry["found"] = true;
      out.push_back(std::move(entry));
    } else if (info.error().code == artifacts::ErrorCode::not_found) {
      out.push_back({{"id", text}, {"found", false}});
    } else {
      return artifacts::problem_for(info.error());
    }
  }
  return service::json_ok(200, {{"artifacts", std::move(out)}});
}

}  // namespace

void add_artifact_routes(http::Router& router, ArtifactStore& store) {
  http::RouteOptions upload;
  upload.max_body_bytes = store.max_artifact_bytes();
  upload.roles = {"operator"};  // a viewer reads; only an operator adds
  upload.sink = [&store](const http::Request& req) -> std::shared_ptr<http::BodySink> {
    std::string type(req.headers.get("content-type").value_or(ArtifactStore::default_media_type));
    if (!valid_media_type(type)) return nullptr;  // the handler answers 415
    return std::make_shared<UploadSink>(store.begin_upload(std::move(type)));
  };
  router.add(http::Method::post, "/v1/artifacts", post_artifact, upload);
  http::RouteOptions small_json;
  small_json.max_body_bytes = 1 << 20;  // 1000 ids fit in ~75 KB
  router.add(http::Method::post, "/v1/artifacts/stat",
             [&store](http::Request& req) { return stat_artifacts(store, req); }, small_json);
  auto get = [&store](http::Request& req) { return get_artifact(store, req); };
  router.add(http::Method::get, "/v1/artifacts/{id}", get);
  router.add(http::Method::head, "/v1/artifacts/{id}", get);
}

}  // namespace seampath::orchestrator_api
