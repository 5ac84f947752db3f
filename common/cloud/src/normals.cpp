// PCA normals over the k nearest neighbours (nanoflann k-d tree; header-only, so this file
// compiles fast, unlike pcl::NormalEstimation). Orientation towards a viewpoint: PCA only gives
// the normal's line, and the sensor is the one point known to be on the visible side.
#include <algorithm>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include "seampath/cloud/normals.hpp"

namespace seampath::cloud {
namespace {

struct PointsAdaptor {
  const std::vector<geom::Vec3>& pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }  // let nanoflann compute it
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                        PointsAdaptor, 3, std::size_t>;

}  // namespace

void estimate_normals(geom::PointCloud& cloud, const NormalOptions& options) {
  cloud.normals.clear();
  const std::size_t n = cloud.points.size();
  if (n < 3) return;
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(std::max(options.k_neighbours, 3)), 3, n);
  const PointsAdaptor adaptor{cloud.points};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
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
