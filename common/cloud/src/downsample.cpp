// Voxel averaging. The voxel grid is a plain hash grid rather than pcl::VoxelGrid: it keeps
// normals (averaged and re-normalised), works in double, and needs no PCL filters component.
#include "seampath/cloud/downsample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace seampath::cloud {
namespace {

struct VoxelKey {
  std::int64_t x, y, z;
  bool operator==(const VoxelKey&) const = default;
};

struct VoxelHash {
  std::size_t operator()(const VoxelKey& k) const {
    // Large primes (Teschner et al. 2003) spread neighbouring voxels over the buckets; unsigned,
    // so that the products wrap instead of overflowing.
    return static_cast<std::size_t>(static_cast<std::uint64_t>(k.x) * 73856093ULL) ^
           static_cast<std::size_t>(static_cast<std::uint64_t>(k.y) * 19349663ULL) ^
           static_cast<std::size_t>(static_cast<std::uint64_t>(k.z) * 83492791ULL);
  }
};

// floor(p / voxel) of a point far outside any cell (an XYZ file may hold 1e300) does not fit an
// int64, and casting it would be undefined; such points share the outermost voxels instead.
std::int64_t voxel_index(double q) {
  constexpr double kLimit = 4.0e18;  // < 2^63
  return static_cast<std::int64_t>(std::clamp(q, -kLimit, kLimit));
}

}  // namespace

geom::PointCloud voxel_downsample(const geom::PointCloud& cloud, double voxel_mm) {
  if (!(voxel_mm > 0)) return cloud;
  const bool normals = cloud.has_normals();
  std::unordered_map<VoxelKey, std::size_t, VoxelHash> slot;
  std::vector<geom::Vec3> sum_p, sum_n;
  std::vector<std::size_t> count;
  std::vector<std::size_t> first;  // first point of each voxel, a fallback normal
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const geom::Vec3 q = (cloud.points[i] / voxel_mm).array().floor();
    const VoxelKey key{voxel_index(q.x()), voxel_index(q.y()), voxel_index(q.z())};
    const auto [it, inserted] = slot.try_emplace(key, sum_p.size());
    if (inserted) {
      sum_p.push_back(geom::Vec3::Zero());
      sum_n.push_back(geom::Vec3::Zero());
      count.push_back(0);
      first.push_back(i);
    }
    sum_p[it->second] += cloud.points[i];
    if (normals) sum_n[it->second] += cloud.normals[i];
    ++count[it->second];
  }
  geom::PointCloud out;
  out.points.reserve(sum_p.size());
  for (std::size_t v = 0; v < sum_p.size(); ++v) {
    out.points.push_back(sum_p[v] / static_cast<double>(count[v]));
    if (!normals) continue;
    // Opposite normals in one voxel (a thin wall seen from both sides) cancel out; keep one.
    const double norm = sum_n[v].norm();
    out.normals.push_back(norm > 1e-9 ? geom::Vec3(sum_n[v] / norm) : cloud.normals[first[v]]);
  }
  return out;
}

}  // namespace seampath::cloud
