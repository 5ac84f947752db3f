#pragma once
// Private: what a ScanSurface holds, shared by scan_surface.cpp, surface_query.cpp and
// surface_line.cpp.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>
#include <memory>
#include <optional>
#include <vector>

#include <nanoflann.hpp>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

namespace detail {
inline constexpr std::size_t kMaxCandidates = 16;  // planes compared per query, at most
inline constexpr double kSameSurfaceCos = 0.985;   // normals within ~10°: the same surface

// The k-d tree holds float copies of the points relative to the scan's centre: half the memory
// traffic of doubles for the search, which dominates a query; distances are then recomputed in
// double, so only the choice among near-equal neighbours sees float rounding (~1e-4 mm).
struct PointsAdaptor {
  const Eigen::Vector3f* pts = nullptr;  // one part of ScanSurface::Impl::fpoints
  std::size_t count = 0;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return count; }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};
// nanoflann's KNNResultSet with a search radius: the tree walk prunes every node farther than
// max(radius, current k-th), so a query far from the scan (outside the gate: a part of the
// sample the scan does not cover) costs a few nodes instead of a walk to the distant nearest.
class BoundedKnn {
 public:
  using DistanceType = float;
  using IndexType = std::size_t;
  using CountType = std::size_t;
  BoundedKnn(std::size_t capacity, float radius2, std::size_t* indices, float* dists)
      : indices_(indices), dists_(dists), capacity_(capacity) {
    dists_[capacity_ - 1] = radius2;
  }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool full() const { return count_ == capacity_; }
  std::size_t offset = 0;  // added to the indices of the part being searched
  bool addPoint(float dist, std::size_t index) {
    index += offset;
    std::size_t i = count_;
    for (; i > 0 && dists_[i - 1] > dist; --i) {
      if (i < capacity_) dists_[i] = dists_[i - 1], indices_[i] = indices_[i - 1];
    }
    if (i < capacity_) dists_[i] = dist, indices_[i] = index;
    if (count_ < capacity_) ++count_;
    return true;
  }
  [[nodiscard]] float worstDist() const { return dists_[capacity_ - 1]; }

 private:
  std::size_t* indices_;
  float* dists_;
  std::size_t capacity_;
  std::size_t count_ = 0;
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                   PointsAdaptor, 3, std::size_t>;

}  // namespace detail

struct ScanSurface::Impl {
  geom::PointCloud cloud;                  // points in use: scan points (mesh vertices), or surfels
  geom::PointCloud input;                  // the scan as given, where cloud holds its surfels
  double surfel_mm = 0;                    // their voxel edge (0: no surfels)
  std::optional<geom::TriangleMesh> mesh;  // with face normals
  std::unique_ptr<raycast::RayScene> rays;  // mesh only: rays and exact closest points
  geom::Vec3 origin = geom::Vec3::Zero();  // the tree's points are (p − origin) in float
  // The k-d tree: one over all points, or, for a big scan, two built in parallel over the halves
  // either side of the median along the longest axis (nanoflann 1.4 builds single-threaded, and
  // the build of a 1M-point scan was the largest fixed cost of a registration). A query searches
  // its own half, then the other only where that half is nearer than its k-th neighbour.
  std::vector<Eigen::Vector3f> fpoints;  // in part order
  std::vector<std::uint32_t> perm;       // fpoints index → cloud index (empty: identity)
  struct Part {
    detail::PointsAdaptor adaptor;
    std::unique_ptr<detail::KdTree> tree;
    std::size_t offset = 0;  // of its points in fpoints
  };
  Part parts[2];
  int nparts = 1;
  int split_dim = 0;
  float split = 0;  // part 0: coordinate ≤ split, part 1: ≥ split (relative to origin, float)
  static constexpr std::size_t kMaxK = 64;

  [[nodiscard]] std::size_t to_cloud(std::size_t i) const { return perm.empty() ? i : perm[i]; }
  void search(detail::BoundedKnn& result, const Eigen::Vector3f& q) const {
    if (nparts == 1) {
      parts[0].tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
      return;
    }
    const float diff = q[split_dim] - split;
    const int first = diff < 0 ? 0 : 1;
    result.offset = parts[first].offset;
    parts[first].tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    if (diff * diff <= result.worstDist()) {
      result.offset = parts[1 - first].offset;
      parts[1 - first].tree->findNeighbors(result, q.data(), nanoflann::SearchParams());
    }
  }

  // Float rounding of the tree's coordinates: a search radius padded so that no point the double
  // test would accept is pruned (candidates_from keeps the same radius).
  static double padded(double radius) { return radius * (1 + 1e-5) + 1e-3; }
  // k nearest (k ≤ kMaxK), nearest first; d2 exact in double.
  std::size_t knn(const geom::Vec3& p, std::size_t k, std::size_t* idx, double* d2) const {
    return knn_bounded(p, std::min(k, kMaxK), std::numeric_limits<float>::max(), idx, d2);
  }
  // The same, only points within radius of p (fewer, or none, when the scan is farther).
  std::size_t knn_within(const geom::Vec3& p, std::size_t k, double radius, std::size_t* idx, double* d2) const {
    const auto r = static_cast<float>(padded(radius));
    return knn_bounded(p, std::min(k, kMaxK), r * r, idx, d2);
  }
  std::size_t knn_bounded(const geom::Vec3& p, std::size_t k, float r2, std::size_t* idx, double* d2) const {
    if (k == 0) return 0;
    const Eigen::Vector3f q = (p - origin).cast<float>();
    float fd2[kMaxK];
    detail::BoundedKnn result(k, r2, idx, fd2);
    search(result, q);
    const std::size_t n = result.size();
    for (std::size_t j = 0; j < n; ++j) {
      idx[j] = to_cloud(idx[j]);
      d2[j] = (cloud.points[idx[j]] - p).squaredNorm();
    }
    return n;
  }
  // Indices of the points within r of p (unsorted, appended to out).
  void within(const geom::Vec3& p, double r, std::vector<std::pair<std::size_t, float>>& out) const {
    const Eigen::Vector3f q = (p - origin).cast<float>();
    const auto r2 = static_cast<float>(r * r);
    std::vector<std::pair<std::size_t, float>> part;
    for (int k = 0; k < nparts; ++k) {
      if (nparts == 2) {
        const float diff = q[split_dim] - split;
        if ((diff < 0) != (k == 0) && diff * diff > r2) continue;
      }
      part.clear();
      parts[k].tree->radiusSearch(q.data(), r2, part, nanoflann::SearchParams(32, 0, false));
      for (const auto& f : part) out.emplace_back(to_cloud(f.first + parts[k].offset), f.second);
    }
  }
  // Local plane of a scan point (cloud only): centroid of its k neighbours and unit normal.
  struct Plane {
    geom::Vec3 centre = geom::Vec3::Zero();
    geom::Vec3 normal = geom::Vec3::UnitZ();
    bool ok = false;  // false: the neighbourhood lies on a line (one stripe), the plane is meaningless
    // Scan with normals only: every one of the k neighbours' normals is within ~10° of this
    // point's (no other surface among them); reach: a little less than the k-th neighbour's
    // distance, so any scan point closer than it is one of the k (see ScanSurface::closest).
    bool flat = false;
    // Scan with normals: a little less than the distance to its wide-th neighbour (every point
    // nearer is one of its wide neighbours; infinite when those are the whole scan).
    float reach = 0;
    // An upper bound of the distance to its (candidates − 1)-th nearest other point.
    // Every one of a query's `candidates` nearest points then lies within 2·d₀ + others of it
    // (d₀: the query's distance to it), so when that is below reach the one nearest point decides
    // the query with the others never searched for (same result as searching them).
    float others = std::numeric_limits<float>::infinity();
    std::uint8_t wide_count = 0;  // its wide neighbours stored in `neighbours` (scan with normals)
  };
  // Computed on first use and cached: a query touches only the scan points near the CAD sample,
  // so a 1M-point scan does not pay for a million PCAs up front. Race-free: the thread that
  // claims state 0 → 1 stores and publishes (→ 2); others compute their own identical copy.
  [[nodiscard]] Plane plane(std::size_t i) const {
    if (state[i].load(std::memory_order_acquire) == 2) return planes[i];
    std::uint32_t wide_indices[kMaxWide];
    const Plane p = compute_plane(i, wide_indices);
    std::uint8_t expected = 0;
    if (state[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(static_cast<void*>(&planes[i]), &p, sizeof(Plane));
      if (p.wide_count > 0) std::memcpy(&neighbours[i * wide], wide_indices, p.wide_count * sizeof(std::uint32_t));
      state[i].store(2, std::memory_order_release);
    }
    return p;
  }
  // The plane if already computed (published), else nullptr.
  [[nodiscard]] const Plane* computed_plane(std::size_t i) const {
    return state[i].load(std::memory_order_acquire) == 2 ? &planes[i] : nullptr;
  }
  // wide_indices: the plane's wide neighbours (wide_count of them), nearest first.
  [[nodiscard]] Plane compute_plane(std::size_t i, std::uint32_t* wide_indices) const;
  // p's `candidates` nearest points within radius, nearest first, taken from the wide
  // neighbours of `hint` (whose plane h is): the caller has checked that they hold them all.
  std::size_t candidates_from(std::size_t hint, const Plane& h, const geom::Vec3& p, double radius, std::size_t* idx,
                              double* d2) const;
  static constexpr std::size_t kMaxWide = 32;
  std::size_t wide = 0;  // neighbours per point in the one-surface test (2 plane_k, ≤ kMaxWide)
  // Raw, uninitialised storage (calloc / malloc): the pages of a big scan's planes and states are
  // faulted in only where a query touches them, not all at build (page faults dominated the
  // build of a 160k-point scan under this VM). A slot is written once, before its state is 2.
  struct FreeDeleter {
    void operator()(void* p) const { std::free(p); }
  };
  static_assert(sizeof(std::atomic<std::uint8_t>) == 1 && std::atomic<std::uint8_t>::is_always_lock_free);
  std::unique_ptr<Plane[], FreeDeleter> planes;
  std::unique_ptr<std::atomic<std::uint8_t>[], FreeDeleter> state;  // zero pages from calloc
  // Scan with normals: each plane's wide neighbours (wide slots per point, written once with
  // its plane): a query hinted with a point whose neighbourhood holds all its candidates takes
  // them from there (ScanSurface::closest with a hint) instead of from the tree.
  std::unique_ptr<std::uint32_t[], FreeDeleter> neighbours;
  std::size_t plane_k = 10;
  geom::Aabb bounds;
  double spacing = 0;
  double max_lateral = 0;
  std::size_t candidates = 1;  // planes compared per query (cloud only)

};

}  // namespace seampath::registration
