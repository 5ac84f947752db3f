// ArtifactClient against the orchestrator's /v1/artifacts API.
#include <nlohmann/json.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/client.hpp"

namespace seampath::artifacts {
namespace {

Error error_from_status(unsigned status, std::string_view what, const std::string& body) {
  std::string detail(what);
  auto problem = nlohmann::json::parse(body, nullptr, false);
  if (problem.is_object() && problem.contains("detail") && problem["detail"].is_string()) {
    detail += ": " + problem["detail"].get<std::string>();
  }
  switch (status) {
    case 400: return {ErrorCode::invalid_id, detail};
    case 404: return {ErrorCode::not_found, detail};
    case 413: return {ErrorCode::too_large, detail};
    default: return {ErrorCode::unavailable, detail + " (HTTP " + std::to_string(status) + ")"};
  }
}

class HttpArtifactClient final : public ArtifactClient {
 public:
  HttpArtifactClient(http::Url url, std::string token) : client_(std::move(url)), token_(std::move(token)) {}

  Result<StoredArtifact> put(std::string_view bytes, std::string media_type) override {
    http::Headers headers = auth();
    headers.set("content-type", media_type);
    auto res = client_.request(http::Method::post, "/v1/artifacts", std::string(bytes), headers);
    if (!res) return fail(ErrorCode::unavailable, "artifact upload failed: " + res.error());
    if (res->status != 201) return tl::make_unexpected(error_from_status(res->status, "artifact upload", res->body));
    auto body = nlohmann::json::parse(res->body, nullptr, false);
    if (!body.is_object() || !body.contains("id") || !body["id"].is_string()) {
      return fail(ErrorCode::unavailable, "artifact upload: unexpected response");
    }
    auto id = ArtifactId::parse(body["id"].get<std::string>());
    if (!id) return tl::make_unexpected(id.error());
    return StoredArtifact{*id, bytes.size(), std::move(media_type)};
  }

  Result<Blob> get(const ArtifactId& id) override {
    auto res = client_.request(http::Method::get, "/v1/artifacts/" + id.str(), {}, auth());
    if (!res) return fail(ErrorCode::unavailable, "artifact download failed: " + res.error());
    if (res->status != 200) {
      return tl::make_unexpected(error_from_status(res->status, "artifact " + id.str(), res->body));
    }
    std::string type(res->headers.get("content-type").value_or("application/octet-stream"));
    return Blob{std::move(res->body), std::move(type)};
  }

 private:
  http::Headers auth() const {
    http::Headers h;
    if (!token_.empty()) h.set("authorization", "Bearer " + token_);
    return h;
  }
  http::Client client_;
  std::string token_;
};

}  // namespace

Result<std::unique_ptr<ArtifactClient>> connect_artifacts_url(std::string_view url, std::string bearer_token) {
  auto parsed = http::parse_url(url);
  if (!parsed) return fail(ErrorCode::unavailable, parsed.error());
  return std::unique_ptr<ArtifactClient>(std::make_unique<HttpArtifactClient>(std::move(*parsed), std::move(bearer_token)));
}

}  // namespace seampath::artifacts
