#pragma once
// Exact ray casting against a triangle mesh with Embree 3: one scene per mesh, built once,
// safe to query from many threads. Embree stays out of this header.
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "seampath/geometry/types.hpp"

namespace seampath::cad {

struct Ray {
  geom::Vec3 origin;
  geom::Vec3 direction;  // non-zero; need not be unit (t is then in units of |direction|)
};

struct RayHit {
  bool hit = false;
  double t = 0;                 // origin + t·direction is the hit point
  std::uint32_t triangle = 0;
  double u = 0, v = 0;          // barycentrics: point = (1−u−v)·v0 + u·v1 + v·v2
};

class RayScene {
 public:
  explicit RayScene(const geom::TriangleMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RayHit intersect(const Ray& ray, double t_min = 0, double t_max = std::numeric_limits<double>::infinity()) const;
  // Batch; `threads` 0 = one per core. Results in ray order.
  std::vector<RayHit> intersect(std::span<const Ray> rays, unsigned threads = 0) const;
  // True when something lies on the open segment (t_min, t_max) of the ray.
  bool occluded(const Ray& ray, double t_min, double t_max) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seampath::cad
