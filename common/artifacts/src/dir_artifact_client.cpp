// ArtifactClient over a local directory: the blob store's layout, with each artifact's media
// type in media/<hex> (written to a temporary name and renamed, so never seen half-written).
#include <fstream>
#include <sstream>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/artifacts/blob_store.hpp"

namespace seampath::artifacts {
namespace {

class DirArtifactClient final : public ArtifactClient {
 public:
  DirArtifactClient(BlobStore store, std::filesystem::path media_dir)
      : store_(std::move(store)), media_dir_(std::move(media_dir)) {}

  Result<StoredArtifact> put(std::string_view bytes, std::string media_type) override {
    auto ref = store_.put(bytes);
    if (!ref) return tl::make_unexpected(ref.error());
    const auto final_path = media_dir_ / ref->id.hex();
    if (!std::filesystem::exists(final_path)) {  // the first media type stays, as in the orchestrator
      const auto tmp = media_dir_ / (ref->id.hex() + ".tmp");
      {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << media_type;
        if (!out.flush()) return fail(ErrorCode::io_error, "cannot write " + tmp.string());
      }
      std::error_code ec;
      std::filesystem::rename(tmp, final_path, ec);
      if (ec) return fail(ErrorCode::io_error, "cannot rename " + tmp.string() + ": " + ec.message());
    }
    return StoredArtifact{ref->id, ref->size, std::move(media_type)};
  }

  Result<Blob> get(const ArtifactId& id) override {
    auto bytes = store_.read(id);
    if (!bytes) return tl::make_unexpected(bytes.error());
    std::ifstream in(media_dir_ / id.hex(), std::ios::binary);
    std::stringstream type;
    type << in.rdbuf();
    std::string media = type.str();
    return Blob{std::move(*bytes), media.empty() ? "application/octet-stream" : media};
  }

 private:
  BlobStore store_;
  std::filesystem::path media_dir_;
};

}  // namespace

Result<std::unique_ptr<ArtifactClient>> open_artifacts_dir(const std::filesystem::path& dir) {
  auto store = BlobStore::open(dir);
  if (!store) return tl::make_unexpected(store.error());
  std::error_code ec;
  std::filesystem::create_directories(dir / "media", ec);
  if (ec) return fail(ErrorCode::io_error, "cannot create " + (dir / "media").string() + ": " + ec.message());
  return std::unique_ptr<ArtifactClient>(std::make_unique<DirArtifactClient>(std::move(*store), dir / "media"));
}

}  // namespace seampath::artifacts
