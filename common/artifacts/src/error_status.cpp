#include "seampath/artifacts/error_status.hpp"

#include "seampath/http/problem.hpp"

namespace seampath::artifacts {

unsigned http_status(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::invalid_id: return 400;
    case ErrorCode::not_found: return 404;
    case ErrorCode::too_large: return 413;
    case ErrorCode::out_of_range: return 416;
    case ErrorCode::conflict: return 409;
    case ErrorCode::invalid_content: return 422;
    case ErrorCode::unavailable: return 502;
    case ErrorCode::io_error: return 500;
  }
  return 500;
}

http::Response problem_for(const Error& error) {
  const unsigned status = http_status(error.code);
  // Internal failures are logged by the caller; their messages may name server paths.
  if (status == 500) return http::problem_response(500, "The artifact store failed; see the server log.");
  return http::problem_response(status, error.message);
}

}  // namespace seampath::artifacts
