#pragma once
// Private to seampath_cloud: a nanoflann k-d tree over a vector of points in double, shared by
// the normal estimation and the line probe.
#include <cstddef>
#include <vector>

#include <nanoflann.hpp>

#include "seampath/geometry/types.hpp"

namespace seampath::cloud::detail {

struct PointsAdaptor {
  const std::vector<geom::Vec3>* pts = nullptr;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*pts)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }  // let nanoflann compute it
};

using PointsKdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>, PointsAdaptor, 3, std::size_t>;

}  // namespace seampath::cloud::detail
