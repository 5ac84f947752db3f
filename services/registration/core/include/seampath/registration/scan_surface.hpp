#pragma once
// The scan as a surface, built once per scan and shared by ICP, residuals and control points
// (issue 5: "correspondences point-to-surface"). With a scanned mesh, a query returns the exact
// closest point on its triangles (Embree point query) and rays hit the triangles (raycast::RayScene).
// Without one, each scan point carries the plane of its k nearest neighbours (centroid + normal,
// from the scan's normals when it has them, else PCA), and a query returns the foot of the
// perpendicular on the closest of its nearest points' planes: a sparse stripe scan is then not penalised for the
// gaps between its stripes. Planes are computed on first use and cached (thread-safe); otherwise
// immutable after build; safe to query from many threads; cheap to copy (shared state).
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include <tl/expected.hpp>

#include "seampath/cloud/line_probe.hpp"
#include "seampath/geometry/types.hpp"
#include "seampath/registration/errors.hpp"

namespace seampath::registration {

struct ScanSurfaceOptions {
  int plane_neighbours = 10;      // k of the local planes (cloud only; at most 64)
  std::size_t plane_candidates = 5;  // a query takes the closest of its n nearest points' planes (≤ 16)
  std::size_t min_points = 10;    // fewer scan points (or mesh vertices) → too_few_points
  // A surface point more than this far sideways from its scan data (past the border of the
  // scanned area, or across a hole) is not a match. 0: auto = 3 × the median distance from a
  // scan point to its k-th neighbour (about 1.5 stripe gaps on a stripe scan of k points/stripe).
  double max_lateral_mm = 0;
  // A dense cloud with normals (at least this many points; 0: never) is reduced to surfels, one
  // per (voxel, surface): the mean point and normal of its points there (a face's normals within
  // ~40° share one; an edge keeps one per face). Queries, planes and the k-d tree then work on ~8×
  // fewer points; each surfel is the plane of its points, noise averaged. Below it, the points.
  std::size_t surfel_min_points = 250000;
  double surfel_points = 16;  // scan points per surfel, which sets the voxel (auto)
  double surfel_mm = 0;      // voxel edge, mm; 0: auto from surfel_points and the scan's density
  unsigned threads = 0;      // for the build: tree halves, spacing (0: one per core; surfels: one below 8M points)
};

struct SurfaceMatch {
  bool found = false;        // false: nothing within the gate, or past the scanned area
  geom::Vec3 point = geom::Vec3::Zero();   // closest surface point (mesh) or foot on the local plane
  geom::Vec3 normal = geom::Vec3::Zero();  // unit surface normal there (sign as the scan's)
  double distance_mm = 0;    // |query − point|
  // Index of the nearest point in use: a scan point (mesh vertex), or on a surfel surface a
  // surfel (not an index into cloud()); a hint for the next query (closest with a hint).
  std::size_t nearest = 0;
  // The scan's own point the match stands on: the nearest point of a cloud (or surfel), the
  // closest point of a mesh's triangle. ICP's pair on the CAD's tangent plane starts here.
  geom::Vec3 source = geom::Vec3::Zero();
};

// A line hit for control points: point = origin + t·direction, or a seam's point near the line.
struct LineHit {
  bool hit = false;
  double t = 0;
  geom::Vec3 point = geom::Vec3::Zero();
  geom::Vec3 normal = geom::Vec3::Zero();
  bool seam = false;        // on the corner line of two planes fitted to the scan points
  double lateral_mm = 0;    // |point − its foot on the line| (seam only)
  std::string miss;         // why there is no hit
  // Of point, mm², from the scan's noise (cloud::LineProbe::covariance); zero from a mesh's triangle.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // A seam of one measured face and one where the registered CAD has it (intersect_line_on_faces):
  // the point moves by registered_gain · δ when that face moves by δ along registered_normal
  // (the pose's share, which the caller knows); zero otherwise.
  geom::Vec3 registered_normal = geom::Vec3::Zero();
  geom::Vec3 registered_gain = geom::Vec3::Zero();
};

// A face of the registered CAD at a control point: the plane normal·x = offset (normal unit).
struct ModelFace {
  geom::Vec3 normal = geom::Vec3::UnitZ();
  double offset = 0;
};

class ScanSurface {
 public:
  // A cloud (normals optional). Errors: empty_input, too_few_points, non_finite (field names the point).
  static tl::expected<ScanSurface, Error> from_cloud(geom::PointCloud scan, const ScanSurfaceOptions& options = {});
  // A scanned mesh: its vertices are the scan points; queries and rays use its triangles.
  static tl::expected<ScanSurface, Error> from_mesh(geom::TriangleMesh mesh, const ScanSurfaceOptions& options = {});

  // Closest point of the scanned surface within gate_mm of p.
  [[nodiscard]] SurfaceMatch closest(const geom::Vec3& p, double gate_mm) const;
  // The same, with a hint: the `nearest` of an earlier match close to p (surface_residuals
  // passes the previous query's, in Morton order). Only a shortcut: the match is the one without the hint (up to
  // ties between equidistant scan points); near the surface it skips the k-d tree.
  static constexpr std::size_t kNoHint = static_cast<std::size_t>(-1);
  [[nodiscard]] SurfaceMatch closest(const geom::Vec3& p, double gate_mm, std::size_t hint) const;
  // ICP's pair for p: the foot on the tangent plane of its nearest scan point (that point and
  // its normal: Chen & Medioni's point-to-plane pair), within gate_mm of p and within the
  // border test's max_lateral_mm sideways of the point. One 1-nearest search and no local
  // plane: over hundreds of pairs the noise of single points averages out, so the per-point
  // plane fit of closest() is not needed to find the pose (residuals, which judge each point,
  // keep it). Needs the scan's normals (a cloud with normals, or surfels); a mesh gets its
  // exact closest point and a cloud without normals closest(), whose plane is a PCA anyway.
  [[nodiscard]] SurfaceMatch closest_tangent(const geom::Vec3& p, double gate_mm) const;
  // Where the line p + t·d (d unit, pointing into the part, |t| ≤ search_mm) meets the surface:
  // the planes fitted to the scan points around the line (cloud::probe_line_growing: a seam's
  // corner where it passes one), whether or not meshing left triangles there; a mesh's
  // triangles (the nearest crossing either way) only where the points give nothing. probe's
  // radius_mm 0: the scan's spacing (at least 1 mm).
  [[nodiscard]] LineHit intersect_line(const geom::Vec3& p, const geom::Vec3& d, double search_mm,
                                       cloud::LineProbeOptions probe = {.radius_mm = 0}) const;
  // The same where the scan's points fix no plane of their own (one stripe on a face, a face seen
  // at grazing incidence): the CAD's faces there (registered, one or two) keep their normals and
  // are each moved along it to the scan points near the line that lie on it (within 3 mm, normals
  // within 30°, clear of the other face); the line meets the moved face, or at two faces the
  // result is their corner line's point nearest to it (seam), from the cylinder around the line
  // (radius doubling up to 24 mm) whose fit is least noisy. Needs 6 points a face.
  [[nodiscard]] LineHit intersect_line_on_faces(const geom::Vec3& p, const geom::Vec3& d, double search_mm,
                                                std::span<const ModelFace> faces) const;

  // The median signed distance from the plane through p with unit normal n of the k scan points
  // (points in use) nearest p within radius_mm, of those `keep` accepts (given the point's index
  // in cloud(); all when it is empty); NaN when there are none.
  [[nodiscard]] double median_offset(const geom::Vec3& p, const geom::Vec3& n, std::size_t k, double radius_mm,
                                     const std::function<bool(std::size_t)>& keep = {}) const;

  // The points in use (the scan's, or its surfels' centres) within radius_mm of p, in no order.
  [[nodiscard]] std::vector<geom::Vec3> points_within(const geom::Vec3& p, double radius_mm) const;

  [[nodiscard]] const geom::PointCloud& cloud() const;   // scan points (mesh vertices) as given, mm
  [[nodiscard]] std::size_t surfel_count() const;        // 0: the points are used as they are
  [[nodiscard]] double surfel_mm() const;                // the voxel edge in use (0: no surfels)
  [[nodiscard]] bool has_mesh() const;
  [[nodiscard]] const geom::Aabb& bounds() const;
  [[nodiscard]] double spacing_mm() const;      // median k-th-neighbour distance of the points (or surfels) in use
  [[nodiscard]] double max_lateral_mm() const;  // the value in use

  struct Impl;

 private:
  explicit ScanSurface(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace seampath::registration
