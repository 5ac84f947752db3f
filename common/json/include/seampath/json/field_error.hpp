#pragma once
#include <string>
#include <string_view>

namespace seampath::json {

// One invalid field of a request: where (RFC 6901 JSON Pointer into the body) and why.
// Shared by schema validation, the geometry codecs and RFC 9457 problem responses.
struct FieldError {
  std::string pointer;
  std::string message;
  friend bool operator==(const FieldError&, const FieldError&) = default;
};

// Escapes a key for use as a JSON Pointer segment ("~" → "~0", "/" → "~1").
std::string pointer_segment(std::string_view key);

}  // namespace seampath::json
