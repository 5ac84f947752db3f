// PCA normals over the k nearest neighbours (nanoflann k-d tree; header-only, so this file
// compiles fast, unlike pcl::NormalEstimation). Orientation towards a viewpoint: PCA only gives
// the normal's line, and the sensor is the one point known to be on the visible side.
#include <algorithm>

#include <Eigen/Eigenvalues>

#include "seampath/cloud/normals.hpp"
#include "points_kdtree.hpp"

namespace seampath::cloud {

void estimate_normals(geom::PointCloud& cloud, const NormalOptions& options) {
  cloud.normals.clear();
  const std::size_t n = cloud.points.size();
  if (n < 3) return;
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(options.k_neighbours, 3)), 3, n);
  const detail::PointsAdaptor adaptor{&cloud.points};
  detail::PointsKdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<std::size_t> idx(k);
  std::vector<double> dist2(k);
  cloud.normals.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Vec3& p = cloud.points[i];
    const std::size_t found = tree.knnSearch(p.data(), k, idx.data(), dist2.data());
    geom::Vec3 mean = geom::Vec3::Zero();
    for (std::size_t j = 0; j < found; ++j) mean += cloud.points[idx[j]];
    mean /= static_cast<double>(found);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < found; ++j) {
      const geom::Vec3 d = cloud.points[idx[j]] - mean;
      cov += d * d.transpose();
    }
    // Eigenvalues ascending: column 0 is the direction of least spread, the surface normal.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    geom::Vec3 normal = eig.eigenvectors().col(0).normalized();
    if (normal.dot(options.viewpoint - p) < 0) normal = -normal;
    cloud.normals[i] = normal;
  }
}

}  // namespace seampath::cloud
