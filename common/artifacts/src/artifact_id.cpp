#include "seampath/artifacts/artifact_id.hpp"

#include <algorithm>

namespace seampath::artifacts {
namespace {

bool is_lower_hex(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }

// Quote untrusted input for an error message without echoing control bytes or megabytes.
std::string describe(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, 80)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > 80) out += "...";
  return "\"" + out + "\"";
}

}  // namespace

Result<ArtifactId> ArtifactId::from_hex(std::string_view hex) {
  if (hex.size() != hex_length || !std::all_of(hex.begin(), hex.end(), is_lower_hex)) {
    return fail(ErrorCode::invalid_id,
                "artifact digest must be 64 lowercase hex digits, got " + describe(hex));
  }
  return ArtifactId(std::string(hex));
}

Result<ArtifactId> ArtifactId::parse(std::string_view text) {
  const std::string_view hex = text.substr(std::min(prefix.size(), text.size()));
  if (!text.starts_with(prefix) || hex.size() != hex_length ||
      !std::all_of(hex.begin(), hex.end(), is_lower_hex)) {
    return fail(ErrorCode::invalid_id,
                "artifact id must be \"sha256:\" + 64 lowercase hex digits, got " + describe(text));
  }
  return ArtifactId(std::string(hex));
}

}  // namespace seampath::artifacts
