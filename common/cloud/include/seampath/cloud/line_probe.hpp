#pragma once
// Where a line meets a surface known only from scan points (paper §6: a control point moved
// along its approach vector onto the scan; online picking on a scan). Stripe scans leave gaps
// of several millimetres between stripes and often no triangles at a seam's corner, so the
// surface is fitted, not meshed: the points within `radius` of the line are split into up to
// four planes (sequential RANSAC, each refined by PCA on its inliers), and the line is crossed
// with them. Two planes meeting at an angle form a corner: the line enters the material at the
// first of their crossings where the corner is concave (a fillet), at the last where it is
// convex (an outside corner). Where the corner line (the seam) passes within seam_capture_mm
// of the line, the result is the seam's point closest to the line: a weld goes where the
// plates meet, not where the line happens to meet one of them.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "seampath/geometry/types.hpp"

namespace seampath::cloud {

struct LineProbeOptions {
  double radius_mm = 3;            // first radius of the cylinder about the line …
  double max_radius_mm = 24;       // … doubled up to this while no surface is found (sparse stripes)
  // A point this close to a plane hypothesis is one of its inliers; refined, the band follows the
  // plane's noise (3σ, 0.2–1.2 mm), and a plane that fails its checks so is tried within this alone.
  double plane_tolerance_mm = 0.3;
  std::size_t min_plane_points = 6;
  // A plane's inliers must span an area, not one stripe's line: their RMS spread across their
  // main axis at least min_spread_mm and min_spread_ratio × the cylinder's radius.
  double min_spread_mm = 1;
  double min_spread_ratio = 0.2;
  double kink_deg = 20;            // two planes whose normals differ this much form a corner
  double seam_capture_mm = 2.5;    // a corner line this close to the line is the point's seam
  double min_cosine = 0.2;         // a plane within ~78° of the line is too grazing to cross
  // true (a registered weld point, whose place the CAD gives): the radius grows to the first hit,
  // checked at the next; where the two disagree, the hit nearer the line's point. false (a pick's
  // ray, no point of its own): every radius is tried; a seam's point found at any wins (the least
  // noisy of those that agree; a corner counts only where its planes meet at 45° or more and
  // both have points within half the cylinder's radius of it), a plane's crossing only where the
  // plane holds three stripes or more and, away from its points, the crossing is not past their
  // edge, and the radii that cross it agree; otherwise no hit.
  bool prefer_near_point = true;
};

struct LineProbe {
  bool hit = false;
  double t = 0;                     // point = p + t·d, or the seam's point (then t is its foot on the line)
  geom::Vec3 point = geom::Vec3::Zero();
  geom::Vec3 normal = geom::Vec3::Zero();  // facing against d; at a seam the planes' bisector
  bool seam = false;                // the point is on a corner line between two fitted planes
  double lateral_mm = 0;            // distance of the point from the line (0 unless seam)
  double radius_mm = 0;             // the cylinder that gave it
  double support_mm = 0;            // a plane's crossing: from the point to that plane's nearest point (0 at a seam)
  // Of point, mm², from the scan's noise in the fitted planes (their offsets' standard errors):
  // along the line for a plane's crossing, across the corner line for a seam's point. What the
  // line's own position adds (the registration's) is the caller's.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t points = 0;           // scan points in that cylinder
  int planes = 0;                   // planes fitted there
  std::string miss;                 // why nothing was found (empty on a hit)
  bool ambiguous = false;           // missed: the radii disagree (a ray is not marched on past it)
};

// The corner line of two planes nA·x = dA and nB·x = dB (unit normals): its point nearest to the
// line p + t·d (d unit), that point's foot t on the line, its distance from the line, and how it
// moves with the planes' offsets δA, δB (by gA·δA + gB·δB, across the corner line). nullopt
// where the planes are (nearly) parallel or the corner line runs along the line.
struct CornerPoint {
  geom::Vec3 point = geom::Vec3::Zero();
  double t = 0;
  double lateral_mm = 0;
  geom::Vec3 gA = geom::Vec3::Zero(), gB = geom::Vec3::Zero();
  // Of point, mm², for independent offsets of these variances.
  [[nodiscard]] Eigen::Matrix3d covariance(double var_A, double var_B) const {
    return var_A * gA * gA.transpose() + var_B * gB * gB.transpose();
  }
};
std::optional<CornerPoint> corner_point(const geom::Vec3& nA, double dA, const geom::Vec3& nB, double dB,
                                        const geom::Vec3& p, const geom::Vec3& d);

// One probe on given points: those within radius of the line (|t| ≤ search_mm + radius) take
// part, the rest are ignored. normals: one per point, or empty (then 3-point hypotheses).
// d must be a unit vector pointing into the material (from the approach side).
LineProbe probe_line(std::span<const geom::Vec3> points, std::span<const geom::Vec3> normals, const geom::Vec3& p,
                     const geom::Vec3& d, double search_mm, double radius_mm, const LineProbeOptions& options = {});

// The probe with a growing radius, on a cloud indexed by the caller: near(c, r, out) appends
// the indices of the points within r of c (duplicates allowed). The radius grows from
// options.radius_mm by doubling to max_radius_mm until the probe hits.
using PointsNear = std::function<void(const geom::Vec3& centre, double radius, std::vector<std::size_t>& out)>;
LineProbe probe_line_growing(std::span<const geom::Vec3> points, std::span<const geom::Vec3> normals,
                             const PointsNear& near, const geom::Vec3& p, const geom::Vec3& d, double search_mm,
                             const LineProbeOptions& options = {});

// A k-d tree over a cloud, for probing many lines (probe_line_growing). Immutable after build; safe from many threads.
class PointProbe {
 public:
  explicit PointProbe(std::vector<geom::Vec3> points, std::vector<geom::Vec3> normals = {});
  ~PointProbe();
  PointProbe(PointProbe&&) noexcept;
  PointProbe& operator=(PointProbe&&) noexcept;
  [[nodiscard]] LineProbe probe(const geom::Vec3& p, const geom::Vec3& d, double search_mm,
                                const LineProbeOptions& options = {}) const;
  // A ray (origin o, unit d) instead of a line: marched from t0 to t1 in steps of max_radius_mm,
  // probed where the cloud first comes near it; the first hit at t ≥ 0 (t from o).
  [[nodiscard]] LineProbe probe_ray(const geom::Vec3& o, const geom::Vec3& d, double t0, double t1,
                                    const LineProbeOptions& options = {}) const;
  [[nodiscard]] std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seampath::cloud
