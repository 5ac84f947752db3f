#pragma once
// DESIGN.md §3: a pick is a ray; p2 = its first exact hit on the triangles (the weld point),
// p1 = where the ray's line enters the mesh's bounding box grown by a clearance (the approach
// point), so that p1 ≠ p2 even for a hit on an outer face and u = p2 − p1 runs along the ray.
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "seampath/cloud/line_probe.hpp"
#include "seampath/raycast/ray_scene.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::cad {

struct Pick {
  bool hit = false;
  geom::Vec3 p1 = geom::Vec3::Zero();
  geom::Vec3 p2 = geom::Vec3::Zero();
  std::uint32_t triangle = 0;
  double u = 0, v = 0;        // barycentrics of p2 in its triangle
  double distance = 0;        // |p2 − origin| in mm
  geom::Vec3 normal = geom::Vec3::Zero();  // the triangle's unit face normal
};

// Slab test: the [t_enter, t_exit] interval of the ray inside the box, if any (t ≥ 0 only).
std::optional<std::pair<double, double>> ray_box_interval(const raycast::Ray& ray, const geom::Aabb& box);

// Clearance of the approach point beyond the mesh's bounding box, by default (DESIGN.md §3).
inline constexpr double kDefaultClearanceMm = 10.0;

// p2 = the scene's refined hit; p1 = p2 − s·d, where the line through p2 along the ray leaves
// the box of the mesh the scene was built from (RayScene::bounds()) grown by clearance_mm on
// every side, going back from p2. p1 does not depend on where the ray starts (a camera inside the
// clearance still gets an approach point outside it), and |p2 − p1| ≥ clearance_mm. A ray that
// misses the box or the triangles gives hit = false. normal = mesh.face_normals[i] when the mesh
// has them, else RayHit::normal. Parallel over `threads` (0 = one per core). Throws
// std::invalid_argument when the scene's triangle count differs from the mesh's, or for a
// clearance that is not a positive finite number.
std::vector<Pick> pick(const raycast::RayScene& scene, const geom::TriangleMesh& mesh, std::span<const raycast::Ray> rays,
                       unsigned threads = 0, double clearance_mm = kDefaultClearanceMm);

// Picking on a scan (online mode): p2 where the ray meets the surface fitted to the scan's points
// (cloud::PointProbe over the scanned mesh's vertices; a seam's corner where the ray passes one),
// so that a pick lands where meshing left no triangles, as at a fillet's corner between stripes.
// p1 as pick()'s, from `bounds` (the scan's box) grown by the clearance. normal: the fitted
// plane's (a seam: the planes' bisector), facing the ray's origin; triangle, u, v: 0.
// The probe pick_on_points needs over a scanned mesh: `points` (its vertices, also those no
// triangle uses; the caller reads them from the file), each with the face normal of the mesh's
// triangle closest to it (`scene` built from `mesh`, which has face normals). The probe fits
// planes from (point, normal) hypotheses, which are surface normals; from three points it may
// fit one stripe's light plane instead (its points are coplanar and span an area): on the sample
// cell's scan that put the middle seam pick 7.3 mm before the corner. Without a triangle within
// reach of some point: no normals at all (three-point hypotheses). Where the file gives each
// point its own normal (a stripe scan's grid normals, scan's decode), the probe takes those
// instead (cloud::PointProbe(points, normals)): a triangle of a stripe mesh can span two faces.
cloud::PointProbe scan_probe(const raycast::RayScene& scene, const geom::TriangleMesh& mesh,
                             std::vector<geom::Vec3> points);

std::vector<Pick> pick_on_points(const cloud::PointProbe& probe, const geom::Aabb& bounds,
                                 std::span<const raycast::Ray> rays, double clearance_mm = kDefaultClearanceMm);

// An HMI click: pixel (u, v) of a pinhole camera (OpenCV convention: z forward, x right, y down;
// pose = camera → base) unprojected to a ray from the camera centre.
struct PinholeCamera {
  geom::Pose pose;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
raycast::Ray unproject(const PinholeCamera& camera, double u, double v);

}  // namespace seampath::cad
