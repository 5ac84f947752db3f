#pragma once
// The one place where artifact errors become HTTP status codes and problem responses.
#include "seampath/artifacts/error.hpp"
#include "seampath/http/message.hpp"

namespace seampath::artifacts {

unsigned http_status(ErrorCode code) noexcept;
http::Response problem_for(const Error& error);

}  // namespace seampath::artifacts
