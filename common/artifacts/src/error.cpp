#include "seampath/artifacts/error.hpp"

namespace seampath::artifacts {

std::string_view to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::invalid_id: return "invalid_id";
    case ErrorCode::not_found: return "not_found";
    case ErrorCode::too_large: return "too_large";
    case ErrorCode::out_of_range: return "out_of_range";
    case ErrorCode::io_error: return "io_error";
    case ErrorCode::conflict: return "conflict";
    case ErrorCode::unavailable: return "unavailable";
    case ErrorCode::invalid_content: return "invalid_content";
  }
  return "unknown";
}

}  // namespace seampath::artifacts
