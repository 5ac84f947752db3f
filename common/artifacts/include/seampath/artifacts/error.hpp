#pragma once
// Typed failures of the artifact code. Cores return them through tl::expected; the HTTP shell
// maps each code to a status in exactly one place (DESIGN.md §8).

#include <string>
#include <string_view>
#include <utility>

#include <tl/expected.hpp>

namespace seampath::artifacts {

enum class ErrorCode {
  invalid_id,    // not "sha256:" + 64 lowercase hex
  not_found,     // no such artifact
  too_large,     // upload exceeds the configured limit
  out_of_range,  // read_range outside the blob
  io_error,      // filesystem or database failure
  conflict,      // operation not allowed in the object's current state
  unavailable,   // the artifact service could not be reached or answered with a server error
  invalid_content,  // the bytes are not what the reader expected (a mesh that does not parse)
};

struct Error {
  ErrorCode code;
  std::string message;
};

// Stable lower-case name of a code, e.g. for logs and problem "type" suffixes.
std::string_view to_string(ErrorCode code) noexcept;

// Shorthand for `return tl::make_unexpected(Error{...})`.
inline tl::unexpected<Error> fail(ErrorCode code, std::string message) {
  return tl::make_unexpected(Error{code, std::move(message)});
}

template <class T>
using Result = tl::expected<T, Error>;

}  // namespace seampath::artifacts
