#pragma once
// Internals of the stripe decoder shared between its translation units.
#include <cstdint>
#include <vector>

#include "seampath/scan/stripe_decoder.hpp"

namespace seampath::scan::detail {

struct Centre {
  float row = 0;  // sub-pixel centre
  std::int32_t seg = -1;
  float sd = 0;  // its standard deviation from the image noise, rows (error propagation of the fit)
};

// Centres of all columns, column after column, each column sorted by row:
// centres of column c are centres[col_begin[c] .. col_begin[c + 1]).
struct ColumnCentres {
  std::vector<Centre> centres;
  std::vector<std::int32_t> col_begin;
};

// Robust noise σ of the image from horizontal neighbour differences (MAD · 1.4826 / √2).
// max_val: an upper bound of the pixel values (GreyImage::max_level).
double estimate_noise(const GreyImage& img, int max_val);

// Peaks per column above the adaptive threshold, with 3-point Gaussian (log-parabola) centres;
// a peak whose fit mispredicts the samples at ±2 rows by more than residual_abs + residual_rel·peak
// is dropped, and so is one whose fitted σ is off the median σ of all peaks by more than a factor
// 1/width_ratio (width_ratio in (0, 1]).
ColumnCentres find_centres(const GreyImage& img, int max_val, double noise_sigma, double pitch_px, double threshold, double residual_abs,
                           double residual_rel, double width_ratio);

}  // namespace seampath::scan::detail
