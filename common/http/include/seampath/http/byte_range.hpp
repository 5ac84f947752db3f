#pragma once
// RFC 9110 §14 single byte ranges ("bytes=0-99", "bytes=100-", "bytes=-50").
#include <cstdint>
#include <optional>
#include <string_view>

namespace seampath::http {

struct ByteRange {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
};

enum class RangeKind { full, partial, unsatisfiable };

struct RangeRequest {
  RangeKind kind = RangeKind::full;
  ByteRange range;  // for partial
};

// A missing, malformed or multi-range header is served in full (as RFC 9110 allows);
// a well-formed range that lies outside the resource is unsatisfiable (416).
RangeRequest parse_range(std::optional<std::string_view> header, std::uint64_t size);

}  // namespace seampath::http
