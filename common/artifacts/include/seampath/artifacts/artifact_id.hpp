#pragma once
// An artifact id is "sha256:" + 64 lowercase hex digits (DESIGN.md §1). Ids arrive from URLs
// and JSON and become file paths, so an ArtifactId can only be built by validating parsing:
// holding one proves it is safe to use in a path.

#include <compare>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "seampath/artifacts/error.hpp"

namespace seampath::artifacts {

class ArtifactId {
 public:
  static constexpr std::string_view prefix = "sha256:";
  static constexpr std::size_t hex_length = 64;

  // Accepts exactly "sha256:" + 64 of [0-9a-f]; anything else is invalid_id.
  static Result<ArtifactId> parse(std::string_view text);
  // Accepts exactly 64 of [0-9a-f] (a digest as printed by Sha256::finish()).
  static Result<ArtifactId> from_hex(std::string_view hex);

  std::string hex() const { return hex_; }                       // 64 hex digits
  std::string str() const { return std::string(prefix) + hex_; }  // "sha256:<hex>"

  friend bool operator==(const ArtifactId&, const ArtifactId&) = default;
  friend std::strong_ordering operator<=>(const ArtifactId&, const ArtifactId&) = default;

 private:
  explicit ArtifactId(std::string hex) : hex_(std::move(hex)) {}
  std::string hex_;
};

}  // namespace seampath::artifacts

template <>
struct std::hash<seampath::artifacts::ArtifactId> {
  std::size_t operator()(const seampath::artifacts::ArtifactId& id) const noexcept {
    return std::hash<std::string>{}(id.hex());
  }
};
