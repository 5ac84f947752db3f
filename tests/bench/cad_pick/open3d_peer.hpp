#pragma once
// Open3D 0.16's t::geometry::RaycastingScene on the same mesh and rays, behind a header that
// does not include Open3D (its headers are slow to compile and noisy under -Wextra).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "seampath/raycast/ray_scene.hpp"

namespace bench {

class Open3dPeer {
 public:
  // rays6: [ox oy oz dx dy dz] per ray, Open3D's layout.
  Open3dPeer(const seampath::geom::TriangleMesh& mesh, std::span<const float> rays6);
  ~Open3dPeer();
  // CastRays on all rays with `threads` TBB threads (Open3D runs them in a tbb::task_arena;
  // 0 = TBB's default). Returns the triangle id per ray, ~0u for a miss. The first call also
  // commits (builds) Open3D's scene: Open3D builds lazily. Open3D 0.16 sets ray.mask = 0, and
  // Debian's Embree is built with ray masks, so every ray misses: the timing is a full traversal
  // that never finds a hit, not a like-for-like figure (see open3d_recipe in raw_embree.hpp).
  std::vector<std::uint32_t> cast(int threads);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bench
