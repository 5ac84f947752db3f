// Line against a surface fitted to scan points (see line_probe.hpp for the model and why).
#include "seampath/cloud/line_probe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Eigenvalues>

#include "points_kdtree.hpp"
#include "plane_footprint.hpp"

namespace seampath::cloud {
namespace {

using geom::Vec3;

constexpr int kMaxPlanes = 4;
constexpr std::size_t kHypotheses = 48;  // plane hypotheses per extraction
constexpr double kMinToleranceMm = 0.2;  // the narrowest inlier band of a plane
constexpr std::size_t kTries = 8;         // hypotheses refined per extraction, best first
constexpr int kRefinements = 4;          // PCA refits on the inliers (a noisy plane's band widens over them)
constexpr double kAgreeCos = 0.866;
constexpr double kEdgeSlackMm = 1.5;      // a crossing this near a plane's points needs no footprint test
constexpr double kFootprintCellMm = 0.5;  // a plane's footprint is judged on one point per cell this size
constexpr double kMaxGapDeg = 200;
constexpr double kCornerReachFactor = 0.5;  // a pick's corner lies this × the radius from each face's points
constexpr double kPickCornerDeg = 45;        // … and its faces meet at least this far from flat
constexpr double kConfirmMm = 0.3;        // two radii agreeing this well agree
constexpr double kMaxBandMm = 1.2;        // the widest inlier band a noisy plane may grow to

struct Plane {
  Vec3 centre = Vec3::Zero(), normal = Vec3::UnitZ();
  std::vector<std::uint32_t> inliers;  // into the local arrays
  Vec3 seen_from = Vec3::Zero();       // the mean of its inliers' normals (zero: none known)
  // The fit's statistics, for the variance of its offset: the inliers' mean, in-plane axes and
  // variances along them, and the noise σ² across the plane.
  Vec3 mean = Vec3::Zero(), axis1 = Vec3::UnitX(), axis2 = Vec3::UnitY();
  double var1 = 0, var2 = 0, noise2 = 0;
  double band = 0;  // the inlier band it ended with
};

struct Local {
  std::vector<Vec3> q, n;  // the points in the cylinder (and their normals, if any)
};

// Whether point i has a normal (a cloud may have none, a point a zero one), and whether that
// normal lies within ~30° of n, in either sense.
bool has_normal(const Local& s, std::uint32_t i) { return !s.n.empty() && s.n[i].squaredNorm() >= 0.25; }
bool normal_agrees(const Local& s, std::uint32_t i, const Vec3& n) {
  return std::abs(s.n[i].dot(n)) >= kAgreeCos * s.n[i].norm();
}

// σ of Gaussian noise whose samples within ±band have a median distance med from the plane:
// the median of |z| for z ~ N(0, 1) cut to |z| < k is q(k), erf(q/√2) = ½·erf(k/√2), so
// med/band = q(k)/k, solved for k = band/σ by bisection. A median, not an RMS: the few points
// beside a corner whose stripe centres the kink biased must not widen the band. Where med
// reaches 0.48·band the spread is nearly uniform: σ is unknown and large (taken as 2 × band).
double untruncated_sigma(double med, double band) {
  if (!(band > 0)) return med / 0.6745;
  auto q = [](double k) {
    const double target = 0.5 * std::erf(k / std::sqrt(2.0));
    double lo = 0, hi = k;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (std::erf(mid / std::sqrt(2.0)) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double r = med / band;
  if (r >= q(0.5) / 0.5) return 2 * band;
  double lo = 0.5, hi = 12;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (q(mid) / mid > r ? lo : hi) = mid;
  }
  return band / (0.5 * (lo + hi));
}

// The median distance of the points idx from the plane (c, n).
double median_distance(const Local& s, const std::vector<std::uint32_t>& idx, const Vec3& c, const Vec3& n) {
  std::vector<double> d;
  d.reserve(idx.size());
  for (const std::uint32_t i : idx) d.push_back(std::abs(n.dot(s.q[i] - c)));
  if (d.empty()) return 0;
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

// Variance of the fitted plane's offset at x (along its normal): σ²(1/n + u²/(n·λ₁) + v²/(n·λ₂)),
// u, v the in-plane distances of x from the inliers' mean (the least-squares plane's standard error).
double offset_variance(const Plane& pl, const Vec3& x) {
  const double n = std::max<double>(1, static_cast<double>(pl.inliers.size()));
  const Vec3 r = x - pl.mean;
  const double u = r.dot(pl.axis1), v = r.dot(pl.axis2);
  return pl.noise2 / n * (1 + u * u / std::max(pl.var1, 1e-12) + v * v / std::max(pl.var2, 1e-12));
}


// The mean of the points idx and the eigen-decomposition of their covariance (ascending: the
// first eigenvector is the plane's normal).
struct Pca {
  Vec3 mean = Vec3::Zero();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
};
Pca pca_of(const Local& s, const std::vector<std::uint32_t>& idx) {
  Pca out;
  for (const std::uint32_t i : idx) out.mean += s.q[i];
  out.mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const std::uint32_t i : idx) cov += (s.q[i] - out.mean) * (s.q[i] - out.mean).transpose();
  out.eig.compute(cov / static_cast<double>(idx.size()));
  return out;
}

std::size_t count_inliers(const Local& s, const std::vector<std::uint32_t>& pool, const Vec3& c, const Vec3& n,
                          double tol) {
  std::size_t k = 0;
  for (const std::uint32_t i : pool) k += std::abs(n.dot(s.q[i] - c)) <= tol;
  return k;
}

// PCA of the pool points within tol of (c, n), repeated. The inliers must span an area, not a
// line: one stripe alone leaves the plane's tilt about it unknown (its RMS spread across its
// main axis must reach min_spread_mm).
// The inlier band follows the plane's own noise: 3 × its σ (the inliers' RMS distance, corrected
// for the band that cut it), between kMinToleranceMm and kMaxBandMm (a clean scan keeps a tight
// band, a noisy one its points, so that the fit averages them and its σ is not understated).
bool refine(const Local& s, const std::vector<std::uint32_t>& pool, double tol, double min_spread, double max_band, Plane& pl) {
  double band = tol;
  for (int round = 0; round <= kRefinements; ++round) {
    pl.inliers.clear();
    for (const std::uint32_t i : pool)
      if (std::abs(pl.normal.dot(s.q[i] - pl.centre)) <= band) pl.inliers.push_back(i);
    if (pl.inliers.size() < 3) return false;
    const Pca fit = pca_of(s, pl.inliers);
    const Vec3& mean = fit.mean;
    const auto& eig = fit.eig;
    if (!(eig.eigenvalues()(1) >= min_spread * min_spread)) return false;
    const double sigma = untruncated_sigma(median_distance(s, pl.inliers, mean, eig.eigenvectors().col(0)), band);
    if (round < kRefinements) band = std::clamp(3 * sigma, kMinToleranceMm, std::max(tol, max_band));
    if (round == kRefinements) {
      pl.mean = mean, pl.axis1 = eig.eigenvectors().col(2), pl.axis2 = eig.eigenvectors().col(1);
      pl.var1 = eig.eigenvalues()(2), pl.var2 = eig.eigenvalues()(1), pl.noise2 = sigma * sigma, pl.band = band;
      // One stripe's points are coplanar too, on the projector's light plane, and where the
      // stripe bends over a corner they span an area: a surface's points face along its normal,
      // a light plane's do not. Half of the inliers with a normal must agree within ~30°.
      if (s.n.empty()) break;
      std::size_t known = 0, agree = 0;
      for (const std::uint32_t i : pl.inliers) {
        if (!has_normal(s, i)) continue;
        ++known;
        agree += normal_agrees(s, i, pl.normal);
      }
      if (known > 0 && 2 * agree < known) return false;
      pl.seen_from = Vec3::Zero();
      for (const std::uint32_t i : pl.inliers) pl.seen_from += s.n[i];
      break;
    }
    const Vec3 n = eig.eigenvectors().col(0);
    pl.centre = mean;
    pl.normal = n.normalized() * (n.dot(pl.normal) < 0 ? -1.0 : 1.0);
  }
  return true;
}

// At a corner each plane's band reaches into the other's points beside the corner line (a
// floor's band takes the wall's lowest points), which bends both fits towards the corner and
// biases the seam's point: each plane is fitted again on its points outside the other's band.
void refit_apart(const Local& s, Plane& pl, const Plane& other) {
  std::vector<std::uint32_t> own;
  for (std::uint32_t i = 0; i < s.q.size(); ++i)
    if (std::abs(pl.normal.dot(s.q[i] - pl.centre)) <= pl.band && std::abs(other.normal.dot(s.q[i] - other.centre)) > other.band)
      own.push_back(i);
  if (own.size() < 6) return;
  const Pca fit = pca_of(s, own);
  const Vec3& mean = fit.mean;
  const auto& eig = fit.eig;
  if (!(eig.eigenvalues()(1) > 0)) return;
  const Vec3 n = eig.eigenvectors().col(0).normalized();
  pl.normal = n.dot(pl.normal) < 0 ? Vec3(-n) : n;
  pl.centre = pl.mean = mean;
  pl.axis1 = eig.eigenvectors().col(2), pl.axis2 = eig.eigenvectors().col(1);
  pl.var1 = eig.eigenvalues()(2), pl.var2 = eig.eigenvalues()(1);
  const double sigma = untruncated_sigma(median_distance(s, own, mean, n), pl.band);
  pl.noise2 = sigma * sigma;
  pl.inliers = std::move(own);
}

// Sequential RANSAC: the best-supported plane, its inliers removed, again. A hypothesis whose
// inliers turn out to be one stripe (no area) gives way to the next best.
std::vector<Plane> fit_planes(const Local& s, double radius, const LineProbeOptions& o) {
  std::vector<Plane> planes;
  std::vector<std::uint32_t> pool(s.q.size());
  for (std::uint32_t i = 0; i < pool.size(); ++i) pool[i] = i;
  std::mt19937 rng(12345);  // deterministic: the same scan, the same answer
  const double spread = std::max(o.min_spread_mm, o.min_spread_ratio * radius);
  struct Hypothesis {
    std::size_t count;
    Vec3 c, n;
  };
  std::vector<Hypothesis> hyps;
  while (planes.size() < kMaxPlanes && pool.size() >= o.min_plane_points) {
    hyps.clear();
    for (std::size_t h = 0; h < kHypotheses; ++h) {
      Vec3 c = Vec3::Zero(), n = Vec3::Zero();
      if (!s.n.empty()) {  // a point and its normal, where it has one
        const std::uint32_t i = pool[(h * pool.size()) / kHypotheses];
        c = s.q[i], n = s.n[i];
      }
      if (!(n.norm() > 1e-9)) {  // three points
        std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
        const Vec3 &a = s.q[pool[pick(rng)]], &b = s.q[pool[pick(rng)]], &e = s.q[pool[pick(rng)]];
        n = (b - a).cross(e - a);
        c = a;
      }
      if (!(n.norm() > 1e-9)) continue;
      n.normalize();
      const std::size_t k = count_inliers(s, pool, c, n, o.plane_tolerance_mm);
      if (k >= o.min_plane_points) hyps.push_back({k, c, n});
    }
    std::sort(hyps.begin(), hyps.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.count > b.count; });
    Plane best;
    bool found = false;
    for (std::size_t h = 0; h < std::min<std::size_t>(hyps.size(), kTries) && !found; ++h) {
      // A band widened for noise can take in a corner's stray points, whose normals then fail the
      // agreement test: the plane is tried again within the tolerance alone.
      for (const double max_band : {kMaxBandMm, o.plane_tolerance_mm}) {
        best.centre = hyps[h].c, best.normal = hyps[h].n;
        found = refine(s, pool, o.plane_tolerance_mm, spread, max_band, best) && best.inliers.size() >= o.min_plane_points;
        if (found) break;
      }
    }
    if (!found) break;
    std::vector<std::uint32_t> rest;
    std::size_t j = 0;
    for (const std::uint32_t i : pool) {  // inliers are in pool order already
      if (j < best.inliers.size() && best.inliers[j] == i) {
        ++j;
        continue;
      }
      rest.push_back(i);
    }
    pool = std::move(rest);
    planes.push_back(std::move(best));
  }
  return planes;
}

// A plane's offset error δ moves its crossing with the line p + t·d by δ/(n·d) along d.
Eigen::Matrix3d crossing_covariance(const Plane& pl, const Vec3& x, const Vec3& d) {
  const double c = pl.normal.dot(d);
  return offset_variance(pl, x) / std::max(c * c, 1e-6) * d * d.transpose();
}

// A pick's crossing x of a plane is taken only where the plane is known there
// (plane_footprint.hpp): its points are three stripes or more (two fit any plane through both:
// one on each face of a step, along the seam), and, away from them (beyond kEdgeSlackMm), x lies
// within kEdgeSlackMm of their hull (not past a plate's edge, where the line may meet another
// surface: a lap's lower plate beside the upper one). The reason where not, else nullptr.
const char* unknown_at(const Local& s, const Plane& pl, const Vec3& x, double support) {
  const Vec3 e1 = pl.normal.unitOrthogonal(), e2 = pl.normal.cross(e1);
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(pl.inliers.size());
  // Points whose own normals say they lie on another surface crossing the band (a block's side)
  // are not this plane's footprint.
  for (const std::uint32_t i : pl.inliers)
    if (!has_normal(s, i) || normal_agrees(s, i, pl.normal))
      xy.emplace_back((s.q[i] - pl.centre).dot(e1), (s.q[i] - pl.centre).dot(e2));
  const Eigen::Vector2d at((x - pl.centre).dot(e1), (x - pl.centre).dot(e2));
  xy = detail::thin_to_grid(xy, kFootprintCellMm);
  if (detail::count_stripe_lines(xy, 3) < 3)
    return "the scanned surface around the approach line is two stripes only, which fit any plane through both";
  if (support > kEdgeSlackMm && detail::distance_outside_hull(xy, at) > kEdgeSlackMm)
    return "the approach line crosses the scanned surface's plane past the surface's points";
  return nullptr;
}

struct Crossing {
  bool ok = false;
  double t = 0;
  double nearest_mm = 0;  // from the crossing to the plane's nearest inlier
};

// The line's crossing with a plane, if not grazing, within the search and near its inliers
// (the plane is only known where its points are).
Crossing cross(const Local& s, const Plane& pl, const Vec3& p, const Vec3& d, double search, double support,
               double min_cosine) {
  const double cosine = pl.normal.dot(d);
  if (std::abs(cosine) < min_cosine) return {};
  const double t = pl.normal.dot(pl.centre - p) / cosine;
  if (std::abs(t) > search) return {};
  const Vec3 x = p + t * d;
  double nearest = std::numeric_limits<double>::infinity();
  for (const std::uint32_t i : pl.inliers) nearest = std::min(nearest, (s.q[i] - x).squaredNorm());
  if (nearest > support * support) return {};
  if (nearest <= kEdgeSlackMm * kEdgeSlackMm) return {true, t, std::sqrt(nearest)};
  // Between the points (stripes) only inside their footprint, up to its edge: seen from x in the
  // plane, the inliers leave no empty sector wider than kMaxGapDeg (a half-plane at an edge,
  // a seam's corner; more where x lies past the edge), so a plate is not extended beyond it.
  const Vec3 e1 = pl.normal.unitOrthogonal(), e2 = pl.normal.cross(e1);
  std::vector<double> angles;
  angles.reserve(pl.inliers.size());
  for (const std::uint32_t i : pl.inliers) {
    const Vec3 r = s.q[i] - x;
    angles.push_back(std::atan2(r.dot(e2), r.dot(e1)));
  }
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * M_PI - angles.back();
  for (std::size_t k = 1; k < angles.size(); ++k) gap = std::max(gap, angles[k] - angles[k - 1]);
  if (gap > kMaxGapDeg * M_PI / 180) return {};
  return {true, t, std::sqrt(nearest)};
}

}  // namespace

std::optional<CornerPoint> corner_point(const Vec3& nA, double dA, const Vec3& nB, double dB, const Vec3& p,
                                        const Vec3& d) {
  const double nn = nA.dot(nB), det = 1 - nn * nn;
  if (!(det > 1e-6)) return std::nullopt;
  const Vec3 k = nA.cross(nB).normalized();
  const Vec3 k0 = ((dA - nn * dB) * nA + (dB - nn * dA) * nB) / det;  // on both planes
  const Vec3 w = p - k0;
  const double dk = d.dot(k), e1 = d.dot(w), e2 = k.dot(w), den = 1 - dk * dk;
  if (!(den > 1e-6)) return std::nullopt;
  CornerPoint c;
  c.t = (dk * e2 - e1) / den;
  c.point = k0 + (e2 - dk * e1) / den * k;
  c.lateral_mm = (c.point - (p + c.t * d)).norm();
  // nA·e = δA, nB·e = δB with e ⟂ K.
  c.gA = (nA - nn * nB) / det, c.gB = (nB - nn * nA) / det;
  return c;
}

LineProbe probe_line(std::span<const Vec3> points, std::span<const Vec3> normals, const Vec3& p, const Vec3& d,
                     double search_mm, double radius_mm, const LineProbeOptions& o) {
  LineProbe out;
  out.radius_mm = radius_mm;
  Local s;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 r = points[i] - p;
    const double along = r.dot(d);
    if (std::abs(along) > search_mm + radius_mm || (r - along * d).squaredNorm() > radius_mm * radius_mm) continue;
    s.q.push_back(points[i]);
    if (normals.size() == points.size()) s.n.push_back(normals[i]);
  }
  out.points = s.q.size();
  if (s.q.size() < o.min_plane_points) {
    out.miss = "no scan points around the approach line";
    return out;
  }
  std::vector<Plane> planes = fit_planes(s, radius_mm, o);
  out.planes = static_cast<int>(planes.size());
  if (planes.empty()) {
    out.miss = "the scan points around the approach line fit no plane";
    return out;
  }
  // A surface the scanner saw from the other side (its points' normals face along d) is the back
  // of the part as the torch comes: a web's far face, not this seam's.
  std::erase_if(planes, [&](const Plane& pl) { return pl.seen_from.dot(d) > 0; });
  if (planes.empty()) {
    out.miss = "the scanned surface around the approach line faces away from it";
    return out;
  }
  for (Plane& pl : planes)
    if (pl.normal.dot(d) > 0) pl.normal = -pl.normal;  // facing the approach side

  // The surfaces nearest the line's point first (a wide cylinder also takes in other features:
  // a block beside the seam, the far edge of a plate); the corner: the nearest plane and the
  // nearest one that differs enough in direction from it.
  // Squared distance of x to the plane's nearest inlier.
  auto nearest_sq = [&](const Plane& pl, const Vec3& x) {
    double g = std::numeric_limits<double>::infinity();
    for (const std::uint32_t i : pl.inliers) g = std::min(g, (s.q[i] - x).squaredNorm());
    return g;
  };
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t k = 0; k < planes.size(); ++k) order.emplace_back(nearest_sq(planes[k], p), k);
  std::sort(order.begin(), order.end());
  std::vector<Plane> sorted;
  for (const auto& [g, k] : order) sorted.push_back(std::move(planes[k]));
  planes = std::move(sorted);
  const double kink_cos = std::cos(o.kink_deg * M_PI / 180);
  int a = 0, b = -1;
  for (int k = 1; k < static_cast<int>(planes.size()) && b < 0; ++k)
    if (std::abs(planes[0].normal.dot(planes[static_cast<std::size_t>(k)].normal)) < kink_cos) b = k;
  const Plane& A = planes[static_cast<std::size_t>(a)];
  if (b < 0) {
    const Crossing ca = cross(s, A, p, d, search_mm, radius_mm, o.min_cosine);
    if (!ca.ok) {
      out.miss = "the approach line does not cross the scanned surface near its points";
      return out;
    }
    if (const char* why = o.prefer_near_point ? nullptr : unknown_at(s, A, p + ca.t * d, ca.nearest_mm)) {
      out.miss = why;
      return out;
    }
    out.hit = true, out.t = ca.t, out.point = p + ca.t * d, out.normal = A.normal, out.support_mm = ca.nearest_mm;
    out.covariance = crossing_covariance(A, out.point, d);
    return out;
  }
  {
    const Plane a0 = planes[static_cast<std::size_t>(a)], b0 = planes[static_cast<std::size_t>(b)];
    refit_apart(s, planes[static_cast<std::size_t>(a)], b0);
    refit_apart(s, planes[static_cast<std::size_t>(b)], a0);
  }
  const Plane& B = planes[static_cast<std::size_t>(b)];
  const Crossing ca = cross(s, A, p, d, search_mm, radius_mm, o.min_cosine);
  const Crossing cb = cross(s, B, p, d, search_mm, radius_mm, o.min_cosine);
  // Concave (a fillet): each plane's points lie in front of the other plane.
  const bool concave = A.normal.dot(B.centre - A.centre) + B.normal.dot(A.centre - B.centre) > 0;
  Crossing c = ca.ok && cb.ok ? Crossing{true, concave ? std::min(ca.t, cb.t) : std::max(ca.t, cb.t)}
                              : (ca.ok ? ca : cb);
  // The corner line K = A ∩ B: its point nearest to the approach line.
  const auto corner = corner_point(A.normal, A.normal.dot(A.centre), B.normal, B.normal.dot(B.centre), p, d);
  // A pick's ray (no point of its own): the corner must be one of the part, not where two planes
  // fitted beside the ray happen to meet: both planes have points near it (not one of them only
  // far off), and they meet at a steep angle (sparse stripes can fit two planes 25–40° apart).
  const double reach = kCornerReachFactor * radius_mm;
  auto part_corner = [&](const Vec3& x) {
    return std::abs(A.normal.dot(B.normal)) <= std::cos(kPickCornerDeg * M_PI / 180) &&
           nearest_sq(A, x) <= reach * reach && nearest_sq(B, x) <= reach * reach;
  };
  if (corner && corner->lateral_mm <= o.seam_capture_mm && std::abs(corner->t) <= search_mm &&
      (o.prefer_near_point || part_corner(corner->point))) {
    out.hit = true, out.seam = true, out.t = corner->t, out.point = corner->point, out.lateral_mm = corner->lateral_mm;
    out.normal = (A.normal + B.normal).normalized();
    out.covariance = corner->covariance(offset_variance(A, corner->point), offset_variance(B, corner->point));
    return out;
  }
  if (!c.ok) {
    out.miss = "the approach line does not cross the scanned surface near its points";
    return out;
  }
  const bool on_a = ca.ok && c.t == ca.t;
  const Plane& hitp = on_a ? A : B;
  const double support = on_a ? ca.nearest_mm : cb.nearest_mm;
  if (const char* why = o.prefer_near_point ? nullptr : unknown_at(s, hitp, p + c.t * d, support)) {
    out.miss = why;
    return out;
  }
  out.hit = true, out.t = c.t, out.point = p + c.t * d, out.normal = hitp.normal;
  out.support_mm = support;
  out.covariance = crossing_covariance(hitp, out.point, d);
  return out;
}


struct PointProbe::Impl {
  std::vector<Vec3> points, normals;
  detail::PointsAdaptor adaptor;
  std::unique_ptr<detail::PointsKdTree> tree;
};

PointProbe::PointProbe(std::vector<Vec3> points, std::vector<Vec3> normals) : impl_(std::make_unique<Impl>()) {
  impl_->points = std::move(points);
  if (normals.size() == impl_->points.size()) impl_->normals = std::move(normals);
  impl_->adaptor.pts = &impl_->points;
  impl_->tree = std::make_unique<detail::PointsKdTree>(3, impl_->adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (!impl_->points.empty()) impl_->tree->buildIndex();
}
PointProbe::~PointProbe() = default;
PointProbe::PointProbe(PointProbe&&) noexcept = default;
PointProbe& PointProbe::operator=(PointProbe&&) noexcept = default;
std::size_t PointProbe::size() const { return impl_->points.size(); }

LineProbe PointProbe::probe(const Vec3& p, const Vec3& d, double search_mm, const LineProbeOptions& o) const {
  std::vector<std::pair<std::size_t, double>> found;
  const PointsNear near = [&](const Vec3& c, double r, std::vector<std::size_t>& out) {
    found.clear();
    impl_->tree->radiusSearch(c.data(), r * r, found, nanoflann::SearchParams(32, 0, false));
    for (const auto& f : found) out.push_back(f.first);
  };
  return probe_line_growing(impl_->points, impl_->normals, near, p, d, search_mm, o);
}

LineProbe PointProbe::probe_ray(const Vec3& o, const Vec3& d, double t0, double t1, const LineProbeOptions& opt) const {
  LineProbe last;
  last.miss = "no scan points along the ray";
  const double step = std::max(opt.max_radius_mm, 1e-3);
  std::vector<std::pair<std::size_t, double>> found;
  for (double t = std::max(t0, 0.0); t <= t1; t += step) {
    const Vec3 c = o + t * d;
    found.clear();
    impl_->tree->radiusSearch(c.data(), step * step, found, nanoflann::SearchParams(32, 0, false));
    if (found.size() < opt.min_plane_points) continue;
    LineProbe r = probe(c, d, 2 * step, opt);
    if (r.hit && t + r.t >= 0) {
      r.t += t;
      return r;
    }
    if (r.ambiguous) return r;  // not marched on past a surface it could not place
    last = r;
  }
  return last;
}

namespace {

// No hit: the radii said different things, or one alone crossed a plane away from its points.
LineProbe ambiguous_miss(std::string why, const LineProbe& at) {
  LineProbe none;
  none.miss = std::move(why);
  none.ambiguous = true, none.points = at.points, none.radius_mm = at.radius_mm;
  return none;
}

bool probes_agree(const LineProbe& a, const LineProbe& b) {
  return (a.point - b.point).norm() <= std::max(kConfirmMm, 3 * std::sqrt(a.covariance.trace() + b.covariance.trace()));
}

// LineProbeOptions::prefer_near_point false (a pick's ray, no point of its own to prefer): every
// radius is tried. A seam's point found at any of them is a feature of the part (two fitted
// planes whose corner line passes within seam_capture_mm of the line, which unrelated surfaces
// rarely do): the narrowest cylinder's, the least disturbed by other features, or a wider one's
// that agrees (within kConfirmMm, or 3σ of the two fits' noise) and is less noisy. Without one,
// a plane's crossing where the plane is known (unknown_at: a narrow cylinder's two stripes fit a
// plane across a corner, a wide one can reach a plate's top beyond its edge); where the radii's
// crossings disagree, nothing is taken. `miss`: what to return where no radius hits (a ray is
// then marched on: probed from further along, the nearest surface may be another).
template <class AtRadius>
LineProbe probe_every_radius(const AtRadius& at_radius, LineProbe miss, const LineProbeOptions& o) {
  std::vector<LineProbe> hits;
  std::optional<LineProbe> seam;
  for (double r = o.radius_mm;; r *= 2) {
    r = std::min(r, o.max_radius_mm);
    LineProbe h = at_radius(r);
    if (h.hit && h.seam) {
      if (seam && !probes_agree(h, *seam)) break;
      if (!seam || h.covariance.trace() < seam->covariance.trace()) seam = std::move(h);
    } else if (seam) {
      break;
    } else if (h.hit) {
      hits.push_back(std::move(h));
    } else if (hits.empty()) {
      miss = std::move(h);
    }
    if (r >= o.max_radius_mm) break;
  }
  if (seam) return *seam;
  if (hits.empty()) return miss;
  const LineProbe& first = hits.front();
  const LineProbe* best = &first;
  for (const LineProbe& h : hits) {
    if ((h.point - first.point).norm() > kConfirmMm)
      return ambiguous_miss("the scan's points around the line fit surfaces " +
                                std::to_string(static_cast<int>(std::round((h.point - first.point).norm()))) +
                                " mm apart at radii " + std::to_string(static_cast<int>(first.radius_mm)) + " and " +
                                std::to_string(static_cast<int>(h.radius_mm)) + " mm",
                            h);
    if (h.covariance.trace() < best->covariance.trace()) best = &h;
  }
  return *best;
}

}  // namespace

LineProbe probe_line_growing(std::span<const Vec3> points, std::span<const Vec3> normals, const PointsNear& near,
                             const Vec3& p, const Vec3& d, double search_mm, const LineProbeOptions& o) {
  LineProbe last;
  last.miss = "no scan points around the approach line";
  if (points.empty()) return last;
  const bool with_normals = normals.size() == points.size();
  std::vector<Vec3> q, n;
  std::vector<std::size_t> idx;
  auto at_radius = [&](double r) {
    // Balls of radius r·√2 every r along the line cover the cylinder of radius r.
    idx.clear();
    for (double t = -search_mm - r; t <= search_mm + r; t += r) near(p + t * d, r * std::sqrt(2.0), idx);
    std::sort(idx.begin(), idx.end());
    idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
    q.clear(), n.clear();
    for (const std::size_t i : idx) {
      q.push_back(points[i]);
      if (with_normals) n.push_back(normals[i]);
    }
    return probe_line(q, n, p, d, search_mm, r, o);
  };
  if (!o.prefer_near_point) return probe_every_radius(at_radius, last, o);
  for (double r = o.radius_mm; r <= o.max_radius_mm * (1 + 1e-9); r *= 2) {
    last = at_radius(r);
    if (last.hit) {
      // Checked at the next radius: a first hit from the points of one stripe (sparse stripes)
      // can sit on a plane tilted about it, and a wider cylinder can take in another feature.
      // Where the two disagree, the one nearer the line's point (the registered weld point).
      const double wider = std::min(2 * r, o.max_radius_mm);
      if (wider <= r) return last;
      const LineProbe check = at_radius(wider);
      // Agreeing, a seam's point wins over a plane's crossing: the corner fixes the point across
      // the seam too, the plane only along the line (a narrow cylinder can hold one face alone).
      const bool agree = check.hit && (check.point - last.point).norm() <= kConfirmMm;
      if (agree && check.seam && !last.seam) return check;
      // Agreeing and of one kind, the fit with the smaller error from the scan's noise: the wider
      // cylinder holds more points of the same planes (a noisy scan's narrow fit is the noisier),
      // and wider still while it agrees with the first hit and keeps getting less noisy.
      if (agree && check.seam == last.seam && check.covariance.trace() < last.covariance.trace()) {
        LineProbe best = check;
        for (double w = wider; w < o.max_radius_mm;) {
          w = std::min(2 * w, o.max_radius_mm);
          LineProbe next = at_radius(w);
          if (!next.hit || next.seam != best.seam || (next.point - last.point).norm() > kConfirmMm ||
              !(next.covariance.trace() < best.covariance.trace()))
            break;
          best = std::move(next);
        }
        return best;
      }
      if (!check.hit || agree) return last;
      return (check.point - p).norm() < (last.point - p).norm() ? check : last;
    }
    if (r >= o.max_radius_mm) break;
    if (r * 2 > o.max_radius_mm) r = o.max_radius_mm / 2;  // the last round at exactly the maximum
  }
  return last;
}

}  // namespace seampath::cloud
