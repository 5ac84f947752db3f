#include "open3d_peer.hpp"

#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>

namespace bench {

namespace o3c = open3d::core;

struct Open3dPeer::Impl {
  open3d::t::geometry::RaycastingScene scene;
  o3c::Tensor rays;  // {N, 6} float32 [ox oy oz dx dy dz], built once outside the timed calls
};

Open3dPeer::Open3dPeer(const seampath::geom::TriangleMesh& mesh, std::span<const float> rays6)
    : impl_(std::make_unique<Impl>()) {
  std::vector<float> v;
  v.reserve(3 * mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.insert(v.end(), {float(p.x()), float(p.y()), float(p.z())});
  std::vector<std::uint32_t> t;
  t.reserve(3 * mesh.triangles.size());
  for (const auto& f : mesh.triangles) t.insert(t.end(), {std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
  const auto nv = static_cast<std::int64_t>(mesh.vertices.size());
  const auto nt = static_cast<std::int64_t>(mesh.triangles.size());
  impl_->scene.AddTriangles(o3c::Tensor(std::move(v), {nv, 3}), o3c::Tensor(std::move(t), {nt, 3}));
  const auto nr = static_cast<std::int64_t>(rays6.size() / 6);
  impl_->rays = o3c::Tensor(std::vector<float>(rays6.begin(), rays6.end()), {nr, 6});
}

Open3dPeer::~Open3dPeer() = default;

std::vector<std::uint32_t> Open3dPeer::cast(int threads) {
  auto result = impl_->scene.CastRays(impl_->rays, threads);
  const o3c::Tensor ids = result.at("primitive_ids").Contiguous();
  const auto* p = ids.GetDataPtr<std::uint32_t>();
  return {p, p + ids.NumElements()};
}

}  // namespace bench
