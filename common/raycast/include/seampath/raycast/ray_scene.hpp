#pragma once
// Exact ray casting and closest points on a triangle mesh with Embree 3: one scene per mesh,
// built once, safe to query from many threads. Embree stays out of this header. Shared by cad
// (picking, visibility), scan (the simulator) and registration (a scanned mesh as a surface).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "seampath/geometry/types.hpp"

namespace seampath::raycast {

struct Ray {
  geom::Vec3 origin;
  geom::Vec3 direction;  // non-zero; need not be unit (t is then in units of |direction|)
};

struct RayHit {
  bool hit = false;
  double t = 0;                 // origin + t·direction is the hit point
  std::uint32_t triangle = 0;
  double u = 0, v = 0;          // barycentrics: point = (1−u−v)·v0 + u·v1 + v·v2
  // Unit face normal of the hit triangle (right-hand rule over v0, v1, v2, in double), zero for a
  // degenerate one: the same rule as geom::compute_face_normals.
  geom::Vec3 normal = geom::Vec3::Zero();
};

// One lane of a coherent packet (RayScene::intersect_coherent): single precision, unrefined.
struct PacketHit {
  bool hit = false;
  std::uint32_t triangle = 0;
  float t = 0;  // Embree's float distance along the ray
};

struct ClosestPoint {
  geom::Vec3 point;             // on the triangle, in double
  std::uint32_t triangle = 0;
  double distance = 0;
};

class RayScene {
 public:
  // Copies the mesh (it need not outlive the scene). Throws std::invalid_argument for a vertex
  // index out of range, std::runtime_error when Embree fails (device, buffers, build).
  explicit RayScene(const geom::TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // First hit with t in [t_min, t_max] (t_min < 0 counts as 0). Embree picks the triangle in
  // single precision; t, u, v are then recomputed in double against that triangle, so the hit
  // point lies on it to double rounding (u, v may stray outside [0, 1] by rounding at an edge).
  RayHit intersect(const Ray& ray, double t_min = 0, double t_max = std::numeric_limits<double>::infinity()) const;
  // Batch; `threads` 0 = one per core. Results in ray order. Faster per ray than single calls
  // (rays go through Embree in packets of 16 and their refinements overlap).
  std::vector<RayHit> intersect(std::span<const Ray> rays, unsigned threads = 0) const;
  // The same on the calling thread into a caller's buffer (out.size() == rays.size()): for callers
  // that already split the work, such as pick().
  void intersect_into(std::span<const Ray> rays, std::span<RayHit> out) const;
  // True when something lies on the open segment (t_min, t_max) of the ray.
  // Single precision only (no refinement): a blocker within float rounding of an end counts or not.
  bool occluded(const Ray& ray, double t_min, double t_max) const;

  // Box of the mesh's vertices (TriangleMesh::bbox(), computed once at construction) and its
  // triangle count: pick() uses them instead of rescanning the mesh on every call.
  [[nodiscard]] const geom::Aabb& bounds() const noexcept;
  [[nodiscard]] std::size_t triangle_count() const noexcept;

  // Up to kPacketSize rays that start close together and point alike (neighbouring pixels of one
  // camera) as one Embree packet with the COHERENT flag, t in [0, t_max]: primary rays of an
  // image trace about 2× faster this way than through intersect_into. Float only: the hit
  // triangle and Embree's t, for callers that refine what they need. out.size() == rays.size().
  static constexpr std::size_t kPacketSize = 16;
  void intersect_coherent(std::span<const Ray> rays, float t_max, std::span<PacketHit> out) const;

  // The exact closest point of the mesh to p within `radius` (nothing farther is looked at), or
  // nullopt. Embree's BVH culls in float, padded so that no closer triangle is missed; the
  // distance to each candidate triangle is computed in double.
  [[nodiscard]] std::optional<ClosestPoint> closest_point(const geom::Vec3& p, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seampath::raycast
