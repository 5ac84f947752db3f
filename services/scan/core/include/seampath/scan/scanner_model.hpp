#pragma once
// The parallel structured-light scanner of the paper's §4 (DESIGN.md §4), in the scanner frame S:
// projector centre (Dp, 0, 0), camera centre (Dp, 0, Ds), both looking along −x; calibration
// plane x = 0. Light plane n holds the projector centre and the line z = W·n on that plane.
// Pixel (r, c): v = r − v0, h = c − h0; P = pixel size / focal length.
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"

namespace seampath::scan {

struct Calibration {
  double Ds = 0;  // camera offset along z from the projector (mm)
  double Dp = 0;  // distance of the centres from the calibration plane (mm)
  double W = 0;   // stripe spacing on the calibration plane (mm)
  double P = 0;   // pixel size / focal length
  double v0 = 0, h0 = 0;  // principal point (row, column)
  int width = 0, height = 0;
  int n_min = 0, n_max = 0;  // stripe index range
  std::array<double, 2> depth_range_mm{0, 0};  // working range of d = Dp − x
};

struct CalibrationError {
  std::string pointer;  // JSON pointer of the bad field, relative to the calibration
  std::string message;
};
// Positive distances, a non-empty index range, an imageable depth range.
std::optional<CalibrationError> validate(const Calibration& c);

// Forward model: the image coordinates (v, h) of a scene point in S, and the light-plane
// coordinate n (not rounded) it lies on. Requires d = Dp − x > 0.
struct ImagePoint {
  double v = 0, h = 0;
  double n = 0;
};
ImagePoint project(const Calibration& c, const geom::Vec3& p_S);

// Equation 7: the point in S seen at (v, h) on stripe n. nullopt where v·P·Dp + W·n = 0.
// Inline: the decoder calls it once per centre.
inline std::optional<geom::Vec3> triangulate(const Calibration& c, double v, double h, double n) {
  const double denom = v * c.P * c.Dp + c.W * n;
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const double k = c.Ds / denom;
  return geom::Vec3(c.Dp - c.Dp * k, h * c.P * c.Dp * k, c.W * n * k);
}

// On the image, stripe n lies at v = Ds/(P·d) − W·n/(P·Dp): the row of stripe n at depth d, and
// the stripe indices a peak at row v can have within the working depth range.
double stripe_row(const Calibration& c, double n, double depth_mm);
std::pair<int, int> candidate_indices(const Calibration& c, double v);  // [first, last], may be empty

}  // namespace seampath::scan
