#pragma once
// Typed input errors of the registration core (DESIGN.md §8: expected failures are data). The
// HTTP shell maps each code to a status and `field` to a JSON pointer in exactly one place.
#include <string>

namespace seampath::registration {

enum class ErrorCode {
  empty_input,          // a cloud with no points
  too_few_points,       // fewer than the configured minimum
  non_finite,           // NaN/Inf in a point, normal or transform
  missing_normals,      // a method or option needs normals the input lacks
  non_rigid_transform,  // initial transform: R not orthonormal within 1e-6, det ≠ +1, bad last row
  unit_mismatch,        // CAD sample extent ≥ 100× or ≤ 1/100 of the scan's: likely m vs mm
  invalid_options,      // a negative gate, zero iterations, …
  invalid_mesh,         // a scanned mesh with an out-of-range vertex index
};

struct Error {
  ErrorCode code;
  std::string field;    // the offending input, e.g. "cad_sample.points[12]", "initial_transform"
  std::string message;  // one human-readable sentence
};

const char* to_string(ErrorCode code);

}  // namespace seampath::registration
