// Stripe decoding (DESIGN.md §4): centres → segments → indices → equation 7.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "stripe_internal.hpp"

namespace seampath::scan {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Segment {
  int count = 0;
  int lo = 0, hi = -1;  // candidate index interval, intersected over the segment's centres
  int n = 0;
  bool indexed = false;
  int first_col = 0, last_col = 0;
  float row_min = 1e30f, row_max = -1e30f;
  float last_row = 0, slope = 0;  // row of the last centre, smoothed row step per column
  // Ends where the stripe goes on in another segment after a kink (a crease of the surface, such
  // as a weld joint), rather than ending at a shadow or occlusion edge: not trimmed.
  bool start_joined = false, end_joined = false;
  // The segment this one goes on from where the stripe ran out of the working depth range (past
  // any stretch where no index fits): the same stripe, so the same index (index_segments).
  int continues = -1;
};

// candidate_indices(c, v) with its constants folded: the linker asks it for every centre.
struct Candidates {
  double lo0, hi0, slope;  // n_lo = lo0 − v·slope, n_hi = hi0 − v·slope
  int n_min, n_max;
  explicit Candidates(const Calibration& c)
      : lo0(c.Dp * c.Ds / (c.W * c.depth_range_mm[1])), hi0(c.Dp * c.Ds / (c.W * c.depth_range_mm[0])),
        slope(c.Dp * c.P / c.W), n_min(c.n_min), n_max(c.n_max) {}
  [[nodiscard]] std::pair<int, int> at(double v) const {
    return {std::max(n_min, static_cast<int>(std::ceil(lo0 - v * slope - 1e-9))),
            std::min(n_max, static_cast<int>(std::floor(hi0 - v * slope + 1e-9)))};
  }
};

// Centres of neighbouring columns that are each other's nearest (within the tolerance) are one
// stripe: the index is constant along a segment.
std::vector<Segment> link_segments(detail::ColumnCentres& cc, const Calibration& c, float tol, float pred_tol,
                                   float pred_sigmas, int max_gap) {
  std::vector<Segment> segs;
  // Segments that ended up to max_gap columns ago: a centre dropped by the shape checks (noise, a
  // speck) must not cut its stripe in two, since every segment needs indexing of its own.
  std::vector<int> dangling;
  const int W = static_cast<int>(cc.col_begin.size()) - 1;
  // Mutual nearest neighbours between the centres of two neighbouring columns. Both columns are
  // sorted by row, so one merge-like sweep finds each centre's nearest in the previous column,
  // and that one's nearest in this column is this centre iff neither of this centre's sorted
  // neighbours is nearer to it.
  std::vector<int> mutual;  // per centre of this column: its mutual nearest in the previous, or −1
  const Candidates candidates(c);
  auto mutual_nearest = [&](int col) {
    const int a0 = cc.col_begin[col], a1 = cc.col_begin[col + 1], b0 = cc.col_begin[col - 1], b1 = cc.col_begin[col];
    mutual.assign(std::size_t(a1 - a0), -1);
    if (b0 == b1) return;
    int j = b0;
    for (int k = a0; k < a1; ++k) {
      const float row = cc.centres[k].row;
      while (j + 1 < b1 && std::abs(cc.centres[j + 1].row - row) <= std::abs(cc.centres[j].row - row)) ++j;
      const float pr = cc.centres[j].row, dist = std::abs(row - pr);
      const bool nearer_above = k > a0 && std::abs(cc.centres[k - 1].row - pr) < dist;
      const bool nearer_below = k + 1 < a1 && std::abs(cc.centres[k + 1].row - pr) <= dist;
      if (!nearer_above && !nearer_below) mutual[std::size_t(k - a0)] = j;
    }
  };
  for (int col = 0; col < W; ++col) {
    if (col > 0) mutual_nearest(col);
    if (max_gap > 0) {
      std::erase_if(dangling, [&](int i) { return segs[i].last_col >= col - 1 || segs[i].last_col < col - 1 - max_gap; });
      if (col >= 2) {
        for (int k = cc.col_begin[col - 2]; k < cc.col_begin[col - 1]; ++k) {
          const int i = cc.centres[k].seg;
          if (segs[i].last_col == col - 2 && segs[i].count >= 2) dangling.push_back(i);
        }
      }
    }
    for (int k = cc.col_begin[col]; k < cc.col_begin[col + 1]; ++k) {
      detail::Centre& ce = cc.centres[k];
      int kink_from = -1;
      if (col > 0) {
        const int prev = mutual[std::size_t(k - cc.col_begin[col])];
        // Along a stripe on a smooth surface the row changes smoothly: once a segment has a
        // slope, the next centre must lie near the extrapolated row (pred_tol). A stripe that
        // meets another at a depth jump, within a pixel or so by chance, steps off that line.
        if (prev >= 0) {
          const Segment& ps = segs[std::size_t(cc.centres[prev].seg)];
          const bool has_slope = ps.count >= 2;
          const float predicted = cc.centres[prev].row + (has_slope ? ps.slope : 0.0f);
          // The prediction tolerance grows with the centres' noise (weak stripes, a noisy image).
          const float sd = std::sqrt(ce.sd * ce.sd + cc.centres[prev].sd * cc.centres[prev].sd);
          const float slope_tol = std::max(pred_tol, pred_sigmas * sd);
          if (std::abs(ce.row - predicted) <= (has_slope ? slope_tol : tol)) {
            ce.seg = cc.centres[prev].seg;
          } else if (std::abs(ce.row - cc.centres[prev].row) <= tol) {
            kink_from = cc.centres[prev].seg;  // continuous in position, not in slope
          }
        }
      }
      if (ce.seg < 0 && !dangling.empty()) {
        // Across a gap the extrapolation is longer: the tolerance grows with it.
        int best = -1;
        float best_err = 0;
        for (int i : dangling) {
          const Segment& ds = segs[std::size_t(i)];
          const int step = col - ds.last_col;
          if (step < 2) continue;  // claimed in this column already
          const float err = std::abs(ce.row - (ds.last_row + ds.slope * float(step)));
          const float gap_tol = std::max(pred_tol, pred_sigmas * std::sqrt(2.0f) * ce.sd) * (1 + 0.5f * float(step - 1));
          if (err <= gap_tol && (best < 0 || err < best_err)) best = i, best_err = err;
        }
        ce.seg = best;
      }
      // A stripe that runs out of the working depth range (or across most of it) would leave its
      // segment no index at all: it goes on as a new segment, decoded where its own rows allow.
      // A stretch where no index fits stays one segment (never indexed), so that the stripe's
      // pieces on either side of it are known to be one stripe.
      const auto [cand_lo, cand_hi] = candidates.at(ce.row - c.v0);
      int continues = -1;
      if (ce.seg >= 0) {
        const Segment& s = segs[std::size_t(ce.seg)];
        const bool no_index_run = s.lo > s.hi && cand_lo > cand_hi;
        if (!no_index_run && std::max(s.lo, cand_lo) > std::min(s.hi, cand_hi)) {
          continues = s.lo <= s.hi ? ce.seg : s.continues;
          ce.seg = -1, kink_from = -1;
        }
      }
      if (ce.seg < 0) {
        ce.seg = static_cast<int>(segs.size());
        segs.push_back({0, c.n_min, c.n_max, 0, false, col, col});
        segs.back().continues = continues;
        if (kink_from >= 0) segs.back().start_joined = true, segs[std::size_t(kink_from)].end_joined = true;
      }
      Segment& s = segs[ce.seg];
      if (s.count > 0) {
        const float step = (ce.row - s.last_row) / float(col - s.last_col);  // per column, also across a gap
        s.slope = s.count == 1 ? step : 0.5f * (s.slope + step);  // smoothed against centre noise
      }
      s.last_col = col, s.last_row = ce.row, ++s.count;
      s.row_min = std::min(s.row_min, ce.row), s.row_max = std::max(s.row_max, ce.row);
      s.lo = std::max(s.lo, cand_lo), s.hi = std::min(s.hi, cand_hi);  // the candidate sets' intersection
    }
  }
  return segs;
}

// Within a column, stripe n + 1 lies one pitch above stripe n (on a smooth surface). Segment
// pairs stacked like that in enough columns get the constraint n_upper = n_lower + 1. The
// constraints are taken strongest first (most columns agreeing) into components whose members'
// indices are fixed relative to each other (a union-find with offsets); each component keeps the
// interval its members' candidates (the depth range, the pattern's ends [n_min, n_max]) leave for
// it. A link that contradicts the links already taken, or that would leave its two components no
// common index, is dropped rather than taken: such a link is a coincidence (two stripes one pitch
// apart across a depth jump, with the stripe between them shadowed), and before 2026-12-24 one
// such link of a few columns rejected every stripe connected to it. A component whose interval
// keeps more than one index stays ambiguous and is rejected, not guessed.
int index_segments(const detail::ColumnCentres& cc, std::vector<Segment>& segs, double pitch, const DecodeOptions& opt) {
  // Votes per lower segment: a short list of (upper segment, count); almost always one entry.
  std::vector<std::vector<std::pair<int, int>>> votes(segs.size());
  const int W = static_cast<int>(cc.col_begin.size()) - 1;
  for (int col = 0; col < W; ++col) {
    for (int k = cc.col_begin[col]; k + 1 < cc.col_begin[col + 1]; ++k) {
      const auto &up = cc.centres[k], &dn = cc.centres[k + 1];
      if (std::abs((dn.row - up.row) / pitch - 1.0) > opt.neighbour_gap_tolerance) continue;
      if (segs[up.seg].count < opt.min_segment_length || segs[dn.seg].count < opt.min_segment_length) continue;
      if (segs[up.seg].lo > segs[up.seg].hi || segs[dn.seg].lo > segs[dn.seg].hi) continue;  // out of range: no index
      auto& list = votes[std::size_t(dn.seg)];
      auto it = std::find_if(list.begin(), list.end(), [&](const auto& v) { return v.first == up.seg; });
      if (it == list.end()) list.emplace_back(up.seg, 1);
      else ++it->second;
    }
  }
  struct Link { int lower, upper, votes; };
  std::vector<Link> links;
  for (std::size_t b = 0; b < votes.size(); ++b) {
    for (const auto& [a, n] : votes[b]) {
      if (n >= opt.min_link_votes) links.push_back({int(b), a, n});
    }
  }
  // Strongest first; ties in a fixed order, so that a decode does not depend on the sort.
  std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) {
    return x.votes != y.votes ? x.votes > y.votes : std::pair(x.lower, x.upper) < std::pair(y.lower, y.upper);
  });
  // parent[i], offset[i] = n_i − n_parent; at a root, [lo, hi] is the component's interval for n_root.
  std::vector<int> parent(segs.size()), offset(segs.size(), 0);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    int root = i, to_root = 0;
    while (parent[root] != root) to_root += offset[root], root = parent[root];
    for (int j = i, rest = to_root; parent[j] != j;) {  // path compression, offsets kept
      const int next = parent[j], step = offset[j];
      parent[j] = root, offset[j] = rest, rest -= step, j = next;
    }
    return std::pair(root, to_root);
  };
  // Points behind each component (at its root): what decides between a stripe's two pieces below.
  std::vector<long> points_behind(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) points_behind[i] = segs[i].count;
  // Component `other` under `root` with n_other = n_root + d, where their intervals leave an index.
  auto join = [&](int root, int other, int d) {
    Segment &r = segs[std::size_t(root)], &o = segs[std::size_t(other)];
    const int lo = std::max(r.lo, o.lo - d), hi = std::min(r.hi, o.hi - d);
    if (lo > hi) return false;
    parent[std::size_t(other)] = root, offset[std::size_t(other)] = d, r.lo = lo, r.hi = hi;
    points_behind[std::size_t(root)] += points_behind[std::size_t(other)];
    return true;
  };
  int dropped = 0;
  for (const Link& l : links) {
    const auto [rb, ob] = find(l.lower);
    const auto [ra, oa] = find(l.upper);
    // n_upper = n_lower + 1  ⇔  n_ra + oa = n_rb + ob + 1.
    if (ra == rb) dropped += oa != ob + 1;
    else dropped += !join(rb, ra, ob + 1 - oa);
  }
  // A stripe that runs out of the working depth range and back into it keeps its index, but
  // past that stretch the range admits only another index (the one that puts its points inside
  // the range, an alias 150–250 mm off): the pieces on either side cannot both be right. The
  // image alone does not say which side is in range; the part is placed in it, so the side
  // with fewer points behind it (its component) is rejected, and both where neither has twice
  // the other's points. Where the two sides agree, they are joined (one component).
  std::vector<char> rejected(segs.size(), 0);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if (segs[i].continues < 0 || segs[i].lo > segs[i].hi) continue;
    const auto [ra, oa] = find(segs[i].continues);
    const auto [rb, ob] = find(int(i));
    if (rejected[std::size_t(ra)] || rejected[std::size_t(rb)]) continue;
    // The two pieces' indices equal: n_rb = n_ra + oa − ob.
    if (ra == rb ? oa == ob : join(ra, rb, oa - ob)) continue;
    ++dropped;
    const long na = points_behind[std::size_t(ra)], nb = points_behind[std::size_t(rb)];
    if (na < 2 * nb) rejected[std::size_t(ra)] = 1;
    if (nb < 2 * na) rejected[std::size_t(rb)] = 1;
  }
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const auto [r, o] = find(int(i));
    const Segment& root = segs[std::size_t(r)];
    Segment& s = segs[i];
    s.indexed = s.count >= opt.min_segment_length && root.lo == root.hi && !rejected[std::size_t(r)];
    s.n = root.lo + o;
  }
  return dropped;
}

}  // namespace

tl::expected<DecodedScan, DecodeError> decode(const GreyImage& img, const Calibration& c, const DecodeOptions& opt) {
  if (auto err = validate(c)) return tl::unexpected(DecodeError{DecodeErrorCode::bad_calibration, err->pointer + ": " + err->message});
  if (img.width != c.width || img.height != c.height ||
      img.data.size() != std::size_t(img.width) * std::size_t(img.height)) {
    return tl::unexpected(DecodeError{DecodeErrorCode::size_mismatch, "image is " + std::to_string(img.width) + "×" +
                                          std::to_string(img.height) + ", calibration expects " + std::to_string(c.width) +
                                          "×" + std::to_string(c.height)});
  }
  DecodedScan out;
  const double pitch = c.W / (c.P * c.Dp);
  auto t0 = Clock::now();
  const int max_val = std::max(1, img.max_level);
  const double noise = detail::estimate_noise(img, max_val);
  const double threshold = std::max(opt.min_contrast, opt.k_noise * noise);
  detail::ColumnCentres cc =
      detail::find_centres(img, max_val, noise, pitch, threshold, opt.fit_residual_noise * noise + 1.0, opt.fit_residual_rel,
                           opt.width_ratio);
  out.ms_centres = ms_since(t0);

  t0 = Clock::now();
  std::vector<Segment> segs = link_segments(cc, c, float(opt.link_tolerance_px), float(opt.link_prediction_tolerance_px),
                                           float(opt.link_prediction_sigmas), opt.max_link_gap_columns);
  const bool any = std::any_of(segs.begin(), segs.end(), [&](const Segment& s) { return s.count >= opt.min_segment_length; });
  if (!any) return tl::unexpected(DecodeError{DecodeErrorCode::no_stripes, "no stripe detected in the image"});
  out.links_dropped = index_segments(cc, segs, pitch, opt);
  for (const Segment& s : segs) {
    if (s.indexed) ++out.stripes_found;
    else ++out.segments_rejected, out.centres_rejected += s.count;
  }
  out.ms_indexing = ms_since(t0);

  t0 = Clock::now();
  out.grid_stripes = c.n_max - c.n_min + 1, out.grid_width = c.width;
  out.grid.assign(std::size_t(out.grid_stripes) * std::size_t(c.width), -1);
  out.points.reserve(cc.centres.size());
  for (int col = 0; col < c.width; ++col) {
    bool any_point = false;
    for (int k = cc.col_begin[col]; k < cc.col_begin[col + 1]; ++k) {
      const Segment& s = segs[cc.centres[k].seg];
      // Segment ends are where a stripe runs into an edge and gets cut: biased centres.
      if (!s.indexed) continue;
      if (!s.start_joined && col < s.first_col + opt.trim_segment_ends) continue;
      if (!s.end_joined && col > s.last_col - opt.trim_segment_ends) continue;
      const auto p = triangulate(c, cc.centres[k].row - c.v0, col - c.h0, s.n);
      if (!p) continue;
      std::int32_t& cell = out.grid[std::size_t(s.n - c.n_min) * std::size_t(c.width) + std::size_t(col)];
      cell = cell == -1 ? std::int32_t(out.points.size()) : -2;  // -2: two centres claim one cell
      out.points.push_back({*p, s.n, cc.centres[k].row, col});
      any_point = true;
    }
    if (!any_point) ++out.empty_columns;
  }
  out.ms_triangulation = ms_since(t0);
  return out;
}

}  // namespace seampath::scan
