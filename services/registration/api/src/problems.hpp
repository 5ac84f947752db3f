#pragma once
// The one mapping of registration core errors to HTTP (DESIGN.md §8): every core Error is bad
// input, a 422 whose errors[0].pointer names the request member it came from.
#include <string>
#include <string_view>

#include "seampath/http/message.hpp"
#include "seampath/registration/errors.hpp"

namespace seampath::registration_api {

// The JSON Pointer of a core Error.field: "cad_sample.points[12]" → "/cad_sample" (the points are
// inside the artifact), "scan.points" → scan_pointer ("/scan/cloud" or "/scan/mesh"),
// "control_points[3].u" → "/control_points/3/u", ICP option names → "/options/<name>".
std::string pointer_for(std::string_view field, std::string_view scan_pointer);

// 422, type urn:seampath:problem:<code with '-' for '_'> (e.g. …:unit-mismatch), detail = message.
http::Response problem_for(const registration::Error& error, std::string_view scan_pointer);

}  // namespace seampath::registration_api
