// A fitted plane's footprint: the stripes it holds, how far a point lies outside its points (see plane_footprint.hpp).
#include "plane_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Eigenvalues>

namespace seampath::cloud::detail {
namespace {

struct Piece {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero(), direction = Eigen::Vector2d::UnitX();
  double length = 0;  // its extent, as a uniform segment's of its spread along its direction
};

std::size_t find(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// A bounded grid's cell of v (the points lie in a probe's cylinder; a far point shares an edge
// cell) and a cell's key.
long long cell_of_value(double v, double cell_mm) {
  return static_cast<long long>(std::clamp(std::floor(v / cell_mm), -1e9, 1e9));
}
std::uint64_t cell_key(long long cx, long long cy) {
  return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffULL);
}

// Points linked within link_mm (a grid of cells that size: each point meets its 3 × 3 cells).
std::vector<std::size_t> link(std::span<const Eigen::Vector2d> xy, double link_mm) {
  std::vector<std::size_t> parent(xy.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  std::vector<std::pair<long long, long long>> cell_of(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    cell_of[i] = {cell_of_value(xy[i].x(), link_mm), cell_of_value(xy[i].y(), link_mm)};
    cells[cell_key(cell_of[i].first, cell_of[i].second)].push_back(i);
  }
  const double link2 = link_mm * link_mm;
  for (std::size_t i = 0; i < xy.size(); ++i)
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find(cell_key(cell_of[i].first + dx, cell_of[i].second + dy));
        if (it == cells.end()) continue;
        for (const std::size_t j : it->second)
          if (j > i && (xy[i] - xy[j]).squaredNorm() <= link2) parent[find(parent, i)] = find(parent, j);
      }
  for (std::size_t i = 0; i < xy.size(); ++i) parent[i] = find(parent, i);
  return parent;
}

// The linked pieces of xy with their centre, direction and length; `area` where one spreads
// across its direction like an area (a dense scan's face), not a stripe.
std::vector<Piece> pieces_of(std::span<const Eigen::Vector2d> xy, const StripeLineOptions& o, bool& area) {
  area = false;
  std::vector<Piece> pieces;
  if (xy.empty() || !(o.link_mm > 0)) return pieces;
  const std::vector<std::size_t> root = link(xy, o.link_mm);
  std::unordered_map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < xy.size(); ++i) members[root[i]].push_back(i);
  for (const auto& [r, idx] : members) {
    if (idx.size() < o.min_piece) continue;
    Piece pc;
    for (const std::size_t i : idx) pc.centre += xy[i];
    pc.centre /= static_cast<double>(idx.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const std::size_t i : idx) cov += (xy[i] - pc.centre) * (xy[i] - pc.centre).transpose();
    cov /= static_cast<double>(idx.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    pc.direction = es.eigenvectors().col(1);
    pc.length = 2 * std::sqrt(3 * std::max(es.eigenvalues()(1), 0.0));
    if (std::sqrt(std::max(es.eigenvalues()(0), 0.0)) > o.on_line_mm) area = true;
    pieces.push_back(pc);
  }
  // Longest first.
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.length > b.length; });
  return pieces;
}

// The pieces grouped into lines: a piece on the line of a longer one (a stripe broken by
// dropped columns) is that stripe. Up to `enough` lines.
std::vector<const Piece*> lines_of(const std::vector<Piece>& pieces, int enough, const StripeLineOptions& o) {
  const double same_cos = std::cos(o.same_deg * M_PI / 180);
  std::vector<const Piece*> lines;
  for (const Piece& pc : pieces) {
    bool joined = false;
    for (const Piece* l : lines) {
      const Eigen::Vector2d r = pc.centre - l->centre;
      const double off = std::abs(r.x() * l->direction.y() - r.y() * l->direction.x());
      const bool aligned = pc.length < 2 * o.link_mm || std::abs(pc.direction.dot(l->direction)) >= same_cos;
      if (off <= o.on_line_mm && aligned) {
        joined = true;
        break;
      }
    }
    if (joined) continue;
    lines.push_back(&pc);
    if (static_cast<int>(lines.size()) >= enough) break;
  }
  return lines;
}

}  // namespace

int count_stripe_lines(std::span<const Eigen::Vector2d> xy, int enough, const StripeLineOptions& o) {
  bool area = false;
  const std::vector<Piece> pieces = pieces_of(xy, o, area);
  if (area) return enough;
  return static_cast<int>(lines_of(pieces, enough, o).size());
}

std::vector<Eigen::Vector2d> thin_to_grid(std::span<const Eigen::Vector2d> xy, double cell_mm) {
  std::vector<Eigen::Vector2d> out;
  if (!(cell_mm > 0)) return {xy.begin(), xy.end()};
  std::unordered_set<std::uint64_t> taken;
  for (const Eigen::Vector2d& q : xy)
    if (taken.insert(cell_key(cell_of_value(q.x(), cell_mm), cell_of_value(q.y(), cell_mm))).second) out.push_back(q);
  return out;
}

double distance_outside_hull(std::span<const Eigen::Vector2d> xy, const Eigen::Vector2d& x) {
  if (xy.empty()) return std::numeric_limits<double>::infinity();
  // Andrew's monotone chain, counter-clockwise.
  std::vector<Eigen::Vector2d> pts(xy.begin(), xy.end());
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto turn = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  auto to_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
  };
  if (hull.size() < 3) {  // all on one point or one line
    double d = (x - hull.front()).norm();
    if (hull.size() == 2) d = to_segment(x, hull[0], hull[1]);
    return d;
  }
  bool inside = true;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d &a = hull[i], &b = hull[(i + 1) % hull.size()];
    if (turn(a, b, x) < 0) inside = false;
    d = std::min(d, to_segment(x, a, b));
  }
  return inside ? 0.0 : d;
}

}  // namespace seampath::cloud::detail
