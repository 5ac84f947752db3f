// Stripe centre finding (DESIGN.md §4). Stripes run across the image, so each column is a 1-D
// signal of Gaussian-like peaks one stripe pitch (W/(P·Dp) rows) apart.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "stripe_internal.hpp"

namespace seampath::scan::detail {

double estimate_noise(const GreyImage& img, int max_val) {
  // Along a row the stripe light changes slowly, so |f(r, c+1) − f(r, c)| is mostly noise:
  // for Gaussian noise its median is 0.6745·√2·σ. Every 8th row is plenty of samples; the
  // median comes from a histogram (differences are small integers), which is linear time.
  std::vector<std::uint32_t> hist(std::size_t(max_val) + 1, 0);
  std::size_t count = 0;
  for (int r = 0; r < img.height; r += 8) {
    const std::uint16_t* f = img.data.data() + static_cast<std::size_t>(r) * img.width;
    for (int c = 0; c + 1 < img.width; ++c) ++hist[std::size_t(std::min(max_val, std::abs(int(f[c + 1]) - int(f[c]))))];
    count += std::size_t(std::max(0, img.width - 1));
  }
  if (count == 0) return 0;
  std::size_t seen = 0;
  int med = 0;
  while (seen + hist[std::size_t(med)] <= count / 2) seen += hist[std::size_t(med++)];
  return med / (0.6745 * std::sqrt(2.0));
}

namespace {

// The cheap gate of every pixel of row r: a local maximum along the column with enough contrast
// over the background half a pitch away. Branch-free so that it vectorises; compiled for AVX2 as
// well, picked at run time, since it touches every pixel and dominates the decode.
__attribute__((target_clones("avx2", "default"))) void peak_gate(
    const std::uint16_t* __restrict up, const std::uint16_t* __restrict m1, const std::uint16_t* __restrict f,
    const std::uint16_t* __restrict p1, const std::uint16_t* __restrict dn, int width, int thr2,
    std::uint8_t* __restrict mask) {
  for (int c = 0; c < width; ++c) {
    const int fc = f[c];
    mask[c] = static_cast<std::uint8_t>((fc > m1[c]) & (fc >= p1[c]) & (2 * fc - up[c] - dn[c] > thr2));
  }
}

}  // namespace

ColumnCentres find_centres(const GreyImage& img, int max_val, double noise_sigma, double pitch_px, double threshold, double residual_abs,
                           double residual_rel, double width_ratio) {
  const int W = img.width, H = img.height;
  // Background of a peak: the mean of the two samples half a pitch above and below, which fall
  // between stripes; a two-sample estimate is cheap enough to test at every pixel.
  const int s = std::max(2, static_cast<int>(std::lround(pitch_px / 2)));
  struct Peak {
    float row, strength, curv, sd;  // curv: −(second difference of the log) = 1/σ² of the fitted Gaussian
  };
  std::vector<std::vector<Peak>> col_rows(static_cast<std::size_t>(W));
  for (auto& col : col_rows) col.reserve(static_cast<std::size_t>(H / pitch_px) + 8);  // no regrowth
  const std::uint16_t* base = img.data.data();
  auto at = [&](int r) { return base + static_cast<std::size_t>(r) * W; };
  // Twice the background-subtracted value, 2f − up − dn, is an integer: the logs of the fit come
  // from a table (the factor 2 only adds ln 2, which cancels in the fit's differences).
  std::vector<float> ln2x(static_cast<std::size_t>(2 * max_val + 2));
  for (std::size_t k = 0; k < ln2x.size(); ++k) ln2x[k] = std::log(float(std::max<std::size_t>(1, k)));
  const int twice_max = 2 * max_val + 1;
  const int thr2 = static_cast<int>(std::floor(2 * threshold));
  // δ = ½(ln t₋ − ln t₊)/den with t = 2f − up − dn, whose noise is √6·σ: to first order
  // sd(δ) = ½·√6·σ·√(1/t₋² + 1/t₊²)/|den|.
  const float sd_scale = float(0.5 * std::sqrt(6.0) * noise_sigma);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(W) + 8, 0);
  for (int r = s; r < H - s; ++r) {
    const std::uint16_t *up = at(r - s), *m2 = at(r - 2), *m1 = at(r - 1), *f = at(r), *p1 = at(r + 1),
                        *p2 = at(r + 2), *dn = at(r + s);
    peak_gate(up, m1, f, p1, dn, W, thr2, mask.data());
    for (int c0 = 0; c0 < W; c0 += 8) {
      std::uint64_t word;
      std::memcpy(&word, mask.data() + c0, 8);
      // Most words are 0 (no peak in these 8 columns); in the others jump from set byte to set
      // byte (mask bytes are 0 or 1) instead of testing each column, which mispredicts.
      for (; word != 0; word &= word - 1) {
        const int c = c0 + __builtin_ctzll(word) / 8;
        if (c >= W) break;
        const int bg2 = up[c] + dn[c];
        // Twice the background-subtracted samples at r−1, r, r+1 (clamped into the log table).
        const int tm = std::clamp(2 * m1[c] - bg2, 1, twice_max), t0 = std::clamp(2 * f[c] - bg2, 1, twice_max),
                  tp = std::clamp(2 * p1[c] - bg2, 1, twice_max);
        // 3-point Gaussian fit: the log of a Gaussian is a parabola, so fitting a parabola to
        // ln(f − bg) at r−1, r, r+1 gives the exact centre of a sampled Gaussian of any width.
        const float a = ln2x[std::size_t(tm)], b = ln2x[std::size_t(t0)], e = ln2x[std::size_t(tp)];
        const float den = a - 2 * b + e;
        if (!(den < 0)) continue;
        const float delta = 0.5f * (a - e) / den;
        if (std::abs(delta) > 0.5f) continue;
        // A stripe cut by a shadow or occlusion edge, or merged with a neighbour, is not a
        // Gaussian: the fitted parabola then mispredicts the samples two rows out. Such centres
        // are biased by up to half a pixel, so they are dropped rather than triangulated.
        // The parabola at ±2 is a − 3b + 3e and 3a − 3b + e, so its exponential is a ratio of the
        // samples themselves: no exp() per peak.
        const float peak = 0.5f * float(2 * f[c] - bg2), tol2 = 2 * float(residual_abs + residual_rel * peak);
        const float rm = float(tm) / float(t0), rp = float(tp) / float(t0);
        const float pred_minus = float(t0) * rm * rm * rm * rp, pred_plus = float(t0) * rm * rp * rp * rp;
        if (std::abs(pred_minus - float(2 * m2[c] - bg2)) > tol2 || std::abs(pred_plus - float(2 * p2[c] - bg2)) > tol2) {
          continue;
        }
        col_rows[static_cast<std::size_t>(c)].push_back(
            {static_cast<float>(r) + delta, peak, -den, sd_scale * std::sqrt(1 / float(tm * tm) + 1 / float(tp * tp)) / -den});
      }
    }
  }
  // A stripe cut just beside its maximum (shadow or occlusion edge) still fits a parabola, only a
  // narrower one: its width is compared with the median width of all peaks, since all stripes
  // have about the same width on the image.
  // Every 4th column is plenty for the median and keeps it cheap.
  // (Compared as curvatures 1/σ², which saves a division per peak; the median maps over.)
  std::vector<float> curvs;
  for (std::size_t c = 0; c < col_rows.size(); c += 4) {
    for (const Peak& p : col_rows[c]) curvs.push_back(p.curv);
  }
  float curv_med = 0;
  if (!curvs.empty()) {
    auto mid = curvs.begin() + std::ptrdiff_t(curvs.size() / 2);
    std::nth_element(curvs.begin(), mid, curvs.end());
    curv_med = *mid;
  }
  const float curv_lo = curv_med * float(width_ratio * width_ratio), curv_hi = curv_med / float(width_ratio * width_ratio);
  ColumnCentres out;
  out.col_begin.reserve(static_cast<std::size_t>(W) + 1);
  for (int c = 0; c < W; ++c) {
    out.col_begin.push_back(static_cast<std::int32_t>(out.centres.size()));
    // Noise on a stripe's top can make two maxima within one stripe: of two centres closer
    // than half a pitch only the stronger is kept.
    float last = -1e9f, last_strength = 0;
    for (auto [row, strength, curv, sd] : col_rows[static_cast<std::size_t>(c)]) {
      if (curv < curv_lo || curv > curv_hi) continue;
      if (row - last < 0.5 * pitch_px) {
        if (strength <= last_strength) continue;
        out.centres.back().row = row, out.centres.back().sd = sd;
      } else {
        out.centres.push_back({row, -1, sd});
      }
      last = row, last_strength = strength;
    }
  }
  out.col_begin.push_back(static_cast<std::int32_t>(out.centres.size()));
  return out;
}

}  // namespace seampath::scan::detail
