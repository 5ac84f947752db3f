// Stripe centre finding (DESIGN.md §4). Stripes run across the image, so each column is a 1-D
// signal of Gaussian-like peaks one stripe pitch (W/(P·Dp) rows) apart.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "stripe_internal.hpp"

namespace seampath::scan::detail {

double estimate_noise(const GreyImage& img) {
  // Along a row the stripe light changes slowly, so |f(r, c+1) − f(r, c)| is mostly noise:
  // for Gaussian noise its median is 0.6745·√2·σ. Every 8th row is plenty of samples; the
  // median comes from a histogram (differences are small integers), which is linear time.
  const int max_val = img.data.empty() ? 0 : *std::max_element(img.data.begin(), img.data.end());
  std::vector<std::uint32_t> hist(std::size_t(max_val) + 1, 0);
  std::size_t count = 0;
  for (int r = 0; r < img.height; r += 8) {
    const std::uint16_t* f = img.data.data() + static_cast<std::size_t>(r) * img.width;
    for (int c = 0; c + 1 < img.width; ++c) ++hist[std::size_t(std::abs(int(f[c + 1]) - int(f[c])))];
    count += std::size_t(std::max(0, img.width - 1));
  }
  if (count == 0) return 0;
  std::size_t seen = 0;
  int med = 0;
  while (seen + hist[std::size_t(med)] <= count / 2) seen += hist[std::size_t(med++)];
  return med / (0.6745 * std::sqrt(2.0));
}

ColumnCentres find_centres(const GreyImage& img, double pitch_px, double threshold, double residual_abs,
                           double residual_rel, double width_ratio) {
  const int W = img.width, H = img.height;
  // Background of a peak: the mean of the two samples half a pitch above and below, which fall
  // between stripes; a two-sample estimate is cheap enough to test at every pixel.
  const int s = std::max(2, static_cast<int>(std::lround(pitch_px / 2)));
  struct Peak {
    float row, strength, var;  // var: fitted Gaussian σ² (rows²)
  };
  std::vector<std::vector<Peak>> col_rows(static_cast<std::size_t>(W));
  for (auto& col : col_rows) col.reserve(static_cast<std::size_t>(H / pitch_px) + 8);  // no regrowth
  const std::uint16_t* base = img.data.data();
  auto at = [&](int r) { return base + static_cast<std::size_t>(r) * W; };
  // Twice the background-subtracted value, 2f − up − dn, is an integer: the logs of the fit come
  // from a table (the factor 2 only adds ln 2, which cancels in the fit's differences).
  const int max_val = img.data.empty() ? 0 : *std::max_element(img.data.begin(), img.data.end());
  std::vector<float> ln2x(static_cast<std::size_t>(2 * max_val + 2));
  for (std::size_t k = 0; k < ln2x.size(); ++k) ln2x[k] = std::log(float(std::max<std::size_t>(1, k)));
  auto ln = [&](int twice) { return double(ln2x[static_cast<std::size_t>(std::clamp(twice, 1, 2 * max_val + 1))]); };
  const int thr2 = static_cast<int>(std::floor(2 * threshold));
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(W) + 8, 0);
  for (int r = s; r < H - s; ++r) {
    const std::uint16_t *up = at(r - s), *m2 = at(r - 2), *m1 = at(r - 1), *f = at(r), *p1 = at(r + 1),
                        *p2 = at(r + 2), *dn = at(r + s);
    // Cheap gate first, branch-free so that it vectorises: local maximum with enough contrast.
    for (int c = 0; c < W; ++c) {
      const int fc = f[c];
      mask[c] = static_cast<std::uint8_t>((fc > m1[c]) & (fc >= p1[c]) & (2 * fc - up[c] - dn[c] > thr2));
    }
    for (int c0 = 0; c0 < W; c0 += 8) {
      std::uint64_t word;
      std::memcpy(&word, mask.data() + c0, 8);
      if (word == 0) continue;  // most of the image: no peak in these 8 columns
      for (int c = c0; c < std::min(W, c0 + 8); ++c) {
        if (!mask[c]) continue;
        const int bg2 = up[c] + dn[c];
        // 3-point Gaussian fit: the log of a Gaussian is a parabola, so fitting a parabola to
        // ln(f − bg) at r−1, r, r+1 gives the exact centre of a sampled Gaussian of any width.
        const double a = ln(2 * m1[c] - bg2), b = ln(2 * f[c] - bg2), e = ln(2 * p1[c] - bg2);
        const double den = a - 2 * b + e;
        if (!(den < 0)) continue;
        const double delta = 0.5 * (a - e) / den;
        if (std::abs(delta) > 0.5) continue;
        // A stripe cut by a shadow or occlusion edge, or merged with a neighbour, is not a
        // Gaussian: the fitted parabola then mispredicts the samples two rows out. Such centres
        // are biased by up to half a pixel, so they are dropped rather than triangulated.
        const double peak = 0.5 * (2 * f[c] - bg2), tol = residual_abs + residual_rel * peak;
        auto predicted = [&](double x) { return peak * std::exp(float(0.5 * (e - a) * x + 0.5 * den * x * x)); };
        if (std::abs(predicted(-2) - 0.5 * (2 * m2[c] - bg2)) > tol ||
            std::abs(predicted(2) - 0.5 * (2 * p2[c] - bg2)) > tol) {
          continue;
        }
        col_rows[static_cast<std::size_t>(c)].push_back(
            {static_cast<float>(r + delta), static_cast<float>(peak), static_cast<float>(-1.0 / den)});
      }
    }
  }
  // A stripe cut just beside its maximum (shadow or occlusion edge) still fits a parabola, only a
  // narrower one: its width is compared with the median width of all peaks, since all stripes
  // have about the same width on the image.
  // Every 4th column is plenty for the median and keeps it cheap.
  std::vector<float> vars;
  for (std::size_t c = 0; c < col_rows.size(); c += 4) {
    for (const Peak& p : col_rows[c]) vars.push_back(p.var);
  }
  float var_med = 0;
  if (!vars.empty()) {
    auto mid = vars.begin() + std::ptrdiff_t(vars.size() / 2);
    std::nth_element(vars.begin(), mid, vars.end());
    var_med = *mid;
  }
  const float var_lo = var_med * float(width_ratio * width_ratio), var_hi = var_med / float(width_ratio * width_ratio);
  ColumnCentres out;
  out.col_begin.reserve(static_cast<std::size_t>(W) + 1);
  for (int c = 0; c < W; ++c) {
    out.col_begin.push_back(static_cast<std::int32_t>(out.centres.size()));
    // Noise on a stripe's top can make two maxima within one stripe: of two centres closer
    // than half a pitch only the stronger is kept.
    float last = -1e9f, last_strength = 0;
    for (auto [row, strength, var] : col_rows[static_cast<std::size_t>(c)]) {
      if (var < var_lo || var > var_hi) continue;
      if (row - last < 0.5 * pitch_px) {
        if (strength <= last_strength) continue;
        out.centres.back().row = row;
      } else {
        out.centres.push_back({row, -1});
      }
      last = row, last_strength = strength;
    }
  }
  out.col_begin.push_back(static_cast<std::int32_t>(out.centres.size()));
  return out;
}

}  // namespace seampath::scan::detail
