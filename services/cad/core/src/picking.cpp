// DESIGN.md §3: p2 (exact first hit, the weld point) and p1 (the entry into the bounding box
// grown by the clearance, the approach point) for each pick ray, and the pinhole unprojection of
// an HMI click.
#include "seampath/cad/picking.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "seampath/raycast/ray_batches.hpp"

namespace seampath::cad {
namespace {

using geom::Vec3;

// Rays per block: RayScene hides its own memory latency inside a block, and pick() then
// prefetches the block's face normals together (one cache miss each on a large mesh).
constexpr std::size_t kBlock = 64;
// A pick on scan points has no CAD faces to fit (the registration's control points do): with
// stripes 20 mm apart crossing a seam at 45°, a web may hold one stripe's line within 24 mm of
// the ray, which fixes no plane. The cylinder grows to 48 mm for a pick, and every radius is
// tried (LineProbeOptions::prefer_near_point = false). Issue 15's online sweep, 192 views: 75 →
// 128 with every pick made where the seam is seen and on it, 56 → 0 with a pick off the seam.
constexpr double kPickMaxRadiusMm = 48;

struct Boxes {
  geom::Aabb mesh;     // the hit must lie on the ray inside this one
  geom::Aabb grown;    // p1 lies on this one's surface
};

Pick to_pick(const raycast::Ray& ray, const raycast::RayHit& hit, const Boxes& boxes, const geom::TriangleMesh& mesh) {
  Pick pick;
  if (!hit.hit) return pick;
  // A ray missing the box cannot hit a triangle inside it: reported as a miss even if float
  // rounding in Embree grazed one.
  if (!ray_box_interval(ray, boxes.mesh)) return pick;
  pick.p2 = ray.origin + hit.t * ray.direction;
  // Back from p2 along the ray until the line leaves the grown box: p2 lies inside it, at least
  // the clearance from each of its faces, so the exit is never at p2 itself.
  const auto back = ray_box_interval(raycast::Ray{pick.p2, -ray.direction}, boxes.grown);
  if (!back || !std::isfinite(back->second)) return pick;
  pick.hit = true;
  pick.p1 = pick.p2 - back->second * ray.direction;
  pick.triangle = hit.triangle;
  pick.u = hit.u;
  pick.v = hit.v;
  pick.distance = (pick.p2 - ray.origin).norm();
  // The mesh's own normals when it has them (they may come from the CAD file); otherwise the
  // geometric one RayScene computed by the same rule as geom::compute_face_normals.
  const bool given = mesh.face_normals.size() == mesh.triangles.size();
  pick.normal = given ? mesh.face_normals[hit.triangle] : hit.normal;
  return pick;
}

void pick_block(const raycast::RayScene& scene, const geom::TriangleMesh& mesh, const Boxes& box,
                std::span<const raycast::Ray> rays, Pick* out) {
  raycast::RayHit hits[kBlock];
  // Search from the ray origin, not from t_enter: a hit exactly on the box face must count.
  scene.intersect_into(rays, std::span(hits, rays.size()));
  if (mesh.face_normals.size() == mesh.triangles.size())
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (hits[i].hit) __builtin_prefetch(&mesh.face_normals[hits[i].triangle]);
  for (std::size_t i = 0; i < rays.size(); ++i) out[i] = to_pick(rays[i], hits[i], box, mesh);
}

}  // namespace

std::optional<std::pair<double, double>> ray_box_interval(const raycast::Ray& ray, const geom::Aabb& box) {
  if (box.empty()) return std::nullopt;
  double t_enter = 0;  // clamped: the part of the line behind the origin is not on the ray
  double t_exit = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double o = ray.origin[k], d = ray.direction[k];
    if (d == 0) {
      // Parallel to this slab: inside it for every t or for none. Handled apart because
      // (min − o)/0 is NaN when o lies on the face, which would poison min/max below.
      if (o < box.min[k] || o > box.max[k]) return std::nullopt;
      continue;
    }
    double t0 = (box.min[k] - o) / d, t1 = (box.max[k] - o) / d;  // divisions: correctly rounded
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return std::nullopt;  // inclusive: a ray grazing a face or edge enters
  }
  return std::pair{t_enter, t_exit};
}

std::vector<Pick> pick(const raycast::RayScene& scene, const geom::TriangleMesh& mesh, std::span<const raycast::Ray> rays,
                       unsigned threads, double clearance_mm) {
  // The scene keeps the box of the mesh it was built from: a single click on a large mesh must
  // not rescan its vertices. The count check catches a scene paired with another mesh.
  if (scene.triangle_count() != mesh.triangles.size())
    throw std::invalid_argument("pick: the scene was built from a different mesh");
  if (!(clearance_mm > 0) || !std::isfinite(clearance_mm))
    throw std::invalid_argument("pick: the clearance must be a positive number of mm");
  std::vector<Pick> picks(rays.size());
  Boxes box{scene.bounds(), scene.bounds()};
  if (!box.grown.empty()) {
    box.grown.min.array() -= clearance_mm;
    box.grown.max.array() += clearance_mm;
  }
  raycast::parallel_ray_chunks(rays.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; b += kBlock)
      pick_block(scene, mesh, box, rays.subspan(b, std::min(kBlock, end - b)), picks.data() + b);
  });
  return picks;
}

cloud::PointProbe scan_probe(const raycast::RayScene& scene, const geom::TriangleMesh& mesh,
                             std::vector<geom::Vec3> points) {
  geom::Aabb bounds;
  for (const auto& p : points) bounds.extend(p);
  std::vector<Vec3> normals(points.size());
  std::atomic<bool> complete{true};
  const double reach = bounds.extent().norm() + 1;
  const std::vector<Vec3> computed =
      mesh.face_normals.size() == mesh.triangles.size() ? std::vector<Vec3>{} : geom::compute_face_normals(mesh);
  const std::vector<Vec3>& faces = computed.empty() ? mesh.face_normals : computed;
  raycast::parallel_ray_chunks(points.size(), 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto c = scene.closest_point(points[i], reach);
      if (c) normals[i] = faces[c->triangle];
      else complete = false;
    }
  });
  if (!complete) normals.clear();  // all or none
  return cloud::PointProbe(std::move(points), std::move(normals));
}

std::vector<Pick> pick_on_points(const cloud::PointProbe& probe, const geom::Aabb& bounds,
                                 std::span<const raycast::Ray> rays, double clearance_mm) {
  if (!(clearance_mm > 0) || !std::isfinite(clearance_mm))
    throw std::invalid_argument("pick_on_points: the clearance must be a positive number of mm");
  cloud::LineProbeOptions options;
  options.max_radius_mm = kPickMaxRadiusMm;
  options.prefer_near_point = false;
  geom::Aabb near = bounds, grown = bounds;
  if (!bounds.empty()) {
    near.min.array() -= options.max_radius_mm, near.max.array() += options.max_radius_mm;
    grown.min.array() -= clearance_mm, grown.max.array() += clearance_mm;
  }
  std::vector<Pick> picks(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const raycast::Ray& ray = rays[i];
    const auto span = ray_box_interval(ray, near);
    if (!span) continue;
    const cloud::LineProbe hit = probe.probe_ray(ray.origin, ray.direction, span->first, span->second, options);
    if (!hit.hit) continue;
    Pick& p = picks[i];
    p.p2 = hit.point;
    const auto back = ray_box_interval(raycast::Ray{p.p2, -ray.direction}, grown);
    if (!back || !std::isfinite(back->second)) continue;
    p.hit = true;
    p.p1 = p.p2 - back->second * ray.direction;
    p.distance = (p.p2 - ray.origin).norm();
    p.normal = hit.normal;
  }
  return picks;
}

raycast::Ray unproject(const PinholeCamera& camera, double u, double v) {
  // OpenCV pinhole: pixel (u, v) ↔ camera-frame direction ((u − cx)/fx, (v − cy)/fy, 1).
  const Vec3 d_camera((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
  return raycast::Ray{camera.pose.position, (camera.pose.to_isometry().linear() * d_camera).normalized()};
}

}  // namespace seampath::cad
