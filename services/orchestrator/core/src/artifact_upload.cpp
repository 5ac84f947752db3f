#include "seampath/orchestrator/artifact_upload.hpp"

#include "artifact_store_state.hpp"

namespace seampath::orchestrator {

artifacts::Result<ArtifactInfo> ArtifactUpload::commit() {
  auto blob = writer_.commit();
  if (!blob) return tl::make_unexpected(blob.error());
  return state_->record(*blob, media_type_);
}

}  // namespace seampath::orchestrator
