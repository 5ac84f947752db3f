#include "seampath/scan/scanner_model.hpp"

#include <cmath>

namespace seampath::scan {

std::optional<CalibrationError> validate(const Calibration& c) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(c.Ds)) return CalibrationError{"/Ds", "Ds must be a positive distance in mm"};
  if (!positive(c.Dp)) return CalibrationError{"/Dp", "Dp must be a positive distance in mm"};
  if (!positive(c.W)) return CalibrationError{"/W", "W must be a positive stripe spacing in mm"};
  if (!positive(c.P)) return CalibrationError{"/P", "P (pixel size / focal length) must be positive"};
  if (!std::isfinite(c.v0) || !std::isfinite(c.h0)) return CalibrationError{"/v0", "the principal point must be finite"};
  if (c.width <= 0) return CalibrationError{"/width", "width must be positive"};
  if (c.height <= 0) return CalibrationError{"/height", "height must be positive"};
  if (c.n_min > c.n_max) return CalibrationError{"/n_max", "the stripe index range [n_min, n_max] is empty"};
  const auto [d_min, d_max] = c.depth_range_mm;
  if (!positive(d_min) || !(d_max > d_min) || !std::isfinite(d_max)) {
    return CalibrationError{"/depth_range_mm", "the depth range must be [d_min, d_max] with 0 < d_min < d_max"};
  }
  // Some stripe of the index range must fall on the image somewhere in the working range.
  bool imageable = false;
  for (double d : {d_min, d_max}) {
    for (int n : {c.n_min, c.n_max}) {
      const double r = stripe_row(c, n, d) + c.v0;
      imageable = imageable || (r >= 0 && r <= c.height - 1);
    }
  }
  const double r_top = stripe_row(c, c.n_max, d_max) + c.v0, r_bottom = stripe_row(c, c.n_min, d_min) + c.v0;
  imageable = imageable || (r_top < 0 && r_bottom > c.height - 1);  // stripes span the whole image
  if (!imageable) {
    return CalibrationError{"/depth_range_mm", "no stripe of [n_min, n_max] falls on the image within the depth range"};
  }
  return std::nullopt;
}

ImagePoint project(const Calibration& c, const geom::Vec3& p) {
  const double d = c.Dp - p.x();
  return {(c.Ds - p.z()) / (c.P * d), p.y() / (c.P * d), p.z() * c.Dp / (c.W * d)};
}

double stripe_row(const Calibration& c, double n, double depth_mm) {
  return c.Ds / (c.P * depth_mm) - c.W * n / (c.P * c.Dp);
}

std::pair<int, int> candidate_indices(const Calibration& c, double v) {
  // n = Dp·(Ds/d − v·P)/W decreases with d: the far end of the range gives the smallest index.
  const auto [d_min, d_max] = c.depth_range_mm;
  const double n_lo = c.Dp * (c.Ds / d_max - v * c.P) / c.W;
  const double n_hi = c.Dp * (c.Ds / d_min - v * c.P) / c.W;
  const int first = std::max(c.n_min, static_cast<int>(std::ceil(n_lo - 1e-9)));
  const int last = std::min(c.n_max, static_cast<int>(std::floor(n_hi + 1e-9)));
  return {first, last};
}

}  // namespace seampath::scan
