#pragma once
// The JSON calibration (scan-calibration.schema.json) as the core's types. The schema has
// checked the shapes; scan::validate checks the values.
#include <optional>

#include <nlohmann/json.hpp>

#include "seampath/scan/scanner_model.hpp"
#include "seampath/scan/stripe_decoder.hpp"

namespace seampath::scan_api {

scan::Calibration decode_calibration(const nlohmann::json& j);

// The optional `detection` settings over the core's defaults: min_contrast → DecodeOptions::
// min_contrast, max_row_jump_px → DecodeOptions::link_tolerance_px, max_depth_jump_mm → the
// mesher's max_jump_mm.
struct Detection {
  scan::DecodeOptions decode;
  std::optional<double> max_depth_jump_mm;  // absent: grid_mesh's default
};
Detection decode_detection(const nlohmann::json& calibration);

}  // namespace seampath::scan_api
