#pragma once
// The body of POST /v1/programs (schema-valid) as a core ExportRequest. Poses go through the
// geometry codec, so a non-finite number or a non-unit quaternion is named by its pointer.
#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/export/program.hpp"
#include "seampath/json/field_error.hpp"

namespace seampath::export_api {

[[nodiscard]] tl::expected<programs::ExportRequest, json::FieldError> decode_request(const nlohmann::json& body);

}  // namespace seampath::export_api
