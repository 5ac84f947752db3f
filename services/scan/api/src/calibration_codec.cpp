#include "calibration_codec.hpp"

namespace seampath::scan_api {

scan::Calibration decode_calibration(const nlohmann::json& j) {
  scan::Calibration c;
  c.Ds = j["Ds"], c.Dp = j["Dp"], c.W = j["W"], c.P = j["P"], c.v0 = j["v0"], c.h0 = j["h0"];
  c.width = j["width"], c.height = j["height"], c.n_min = j["n_min"], c.n_max = j["n_max"];
  c.depth_range_mm = {j["depth_range_mm"][0].get<double>(), j["depth_range_mm"][1].get<double>()};
  return c;
}

Detection decode_detection(const nlohmann::json& calibration) {
  Detection d;
  const nlohmann::json j = calibration.value("detection", nlohmann::json::object());
  d.decode.min_contrast = j.value("min_contrast", d.decode.min_contrast);
  d.decode.link_tolerance_px = j.value("max_row_jump_px", d.decode.link_tolerance_px);
  if (j.contains("max_depth_jump_mm")) d.max_depth_jump_mm = j["max_depth_jump_mm"].get<double>();
  return d;
}

}  // namespace seampath::scan_api
