#pragma once
// A plane fitted to stripe points is known only where its points are (issue 15).
//
// How many straight lines a plane's points lie on. A stripe scan samples a face along
// its stripes, each a straight line on a plane; two parallel lines are coplanar with any plane
// through both, so a plane held by two stripes only (one on each of two faces of a step, the
// stripes running along the seam) is not known between them. Three or more lines that one plane
// holds are a face.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace seampath::cloud::detail {

struct StripeLineOptions {
  double link_mm = 3;        // points this close are one stripe's (stripes lie ≥ ~17 mm apart)
  double on_line_mm = 1.5;   // a piece whose centre lies this close to a longer one's line is the same stripe
  double same_deg = 20;      // … and runs within this of its direction (where it is long enough to tell)
  std::size_t min_piece = 3; // fewer points linked: noise, not counted
};

// The lines among xy (coordinates in the plane), counted up to `enough` (then it stops). Points
// linked into an area rather than a line (a dense scan, not stripes) count as `enough`.
int count_stripe_lines(std::span<const Eigen::Vector2d> xy, int enough, const StripeLineOptions& options = {});

// xy thinned to at most one point per cell_mm square (the first in each): a dense scan's plane
// can hold 10^5 points in a probe's cylinder, and the stripes and the hull need no more.
std::vector<Eigen::Vector2d> thin_to_grid(std::span<const Eigen::Vector2d> xy, double cell_mm);

// How far x lies outside the convex hull of xy (0 inside or on it; infinity for no points): a
// line crossing a plate's plane past the plate's edge, where another surface may be (a lap's
// upper plate seen beside the lower plate it stands on).
double distance_outside_hull(std::span<const Eigen::Vector2d> xy, const Eigen::Vector2d& x);

}  // namespace seampath::cloud::detail
