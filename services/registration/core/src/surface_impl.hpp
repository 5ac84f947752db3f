#pragma once
// Private: what a ScanSurface holds, shared by scan_surface.cpp, surface_mesh.cpp and
// surface_line.cpp.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <nanoflann.hpp>

#include "seampath/cad/ray_scene.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

namespace detail {
// The k-d tree holds float copies of the points relative to the scan's centre: half the memory
// traffic of doubles for the search, which dominates a query; distances are then recomputed in
// double, so only the choice among near-equal neighbours sees float rounding (~1e-4 mm).
struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>* pts = nullptr;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*pts)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                   PointsAdaptor, 3, std::size_t>;

// Exact closest point on the mesh within radius (Embree point query over the RayScene's BVH).
struct MeshClosest {
  bool found = false;
  geom::Vec3 point = geom::Vec3::Zero();
  std::uint32_t triangle = 0;
};
MeshClosest closest_on_mesh(const ScanSurface::Impl& s, const geom::Vec3& p, double radius);
}  // namespace detail

struct ScanSurface::Impl {
  geom::PointCloud cloud;                  // scan points (mesh vertices)
  std::optional<geom::TriangleMesh> mesh;  // with face normals
  std::unique_ptr<cad::RayScene> rays;     // mesh only
  geom::Vec3 origin = geom::Vec3::Zero();  // the tree's points are (p − origin) in float
  std::vector<Eigen::Vector3f> fpoints;
  detail::PointsAdaptor adaptor;
  std::unique_ptr<detail::KdTree> tree;
  static constexpr std::size_t kMaxK = 64;

  // k nearest (k ≤ kMaxK), nearest first; d2 exact in double.
  std::size_t knn(const geom::Vec3& p, std::size_t k, std::size_t* idx, double* d2) const {
    const Eigen::Vector3f q = (p - origin).cast<float>();
    float fd2[kMaxK];
    const std::size_t n = tree->knnSearch(q.data(), std::min(k, kMaxK), idx, fd2);
    for (std::size_t j = 0; j < n; ++j) d2[j] = (cloud.points[idx[j]] - p).squaredNorm();
    return n;
  }
  // Indices of the points within r of p (unsorted, appended to out).
  void within(const geom::Vec3& p, double r, std::vector<std::pair<std::size_t, float>>& out) const {
    const Eigen::Vector3f q = (p - origin).cast<float>();
    tree->radiusSearch(q.data(), static_cast<float>(r * r), out, nanoflann::SearchParams(32, 0, false));
  }
  // Local plane of a scan point (cloud only): centroid of its k neighbours and unit normal.
  struct Plane {
    geom::Vec3 centre = geom::Vec3::Zero();
    geom::Vec3 normal = geom::Vec3::UnitZ();
    bool ok = false;  // false: the neighbourhood lies on a line (one stripe), the plane is meaningless
  };
  // Computed on first use and cached: a query touches only the scan points near the CAD sample,
  // so a 1M-point scan does not pay for a million PCAs up front. Race-free: the thread that
  // claims state 0 → 1 stores and publishes (→ 2); others compute their own identical copy.
  [[nodiscard]] Plane plane(std::size_t i) const {
    if (state[i].load(std::memory_order_acquire) == 2) return planes[i];
    const Plane p = compute_plane(i);
    std::uint8_t expected = 0;
    if (state[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      planes[i] = p;
      state[i].store(2, std::memory_order_release);
    }
    return p;
  }
  [[nodiscard]] Plane compute_plane(std::size_t i) const;
  mutable std::vector<Plane> planes;
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> state;
  std::size_t plane_k = 10;
  geom::Aabb bounds;
  double spacing = 0;
  double max_lateral = 0;
  std::size_t candidates = 1;  // planes compared per query (cloud only)

};

}  // namespace seampath::registration
