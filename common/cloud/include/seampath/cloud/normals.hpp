#pragma once
// Normals of a point cloud by PCA over its nearest neighbours, oriented towards the sensor.
#include "seampath/geometry/types.hpp"

namespace seampath::cloud {

struct NormalOptions {
  int k_neighbours = 12;  // PCA neighbourhood size (points, including the query point)
  // Normals are flipped to face this point (same frame as the cloud). Default: the cloud frame's
  // origin, which for a patch in its scanner frame is the sensor.
  geom::Vec3 viewpoint = geom::Vec3::Zero();
};

// PCA normal (smallest-eigenvalue eigenvector of the k-NN covariance) of every point, oriented
// towards options.viewpoint. Replaces any existing normals. Clouds with < 3 points get none.
void estimate_normals(geom::PointCloud& cloud, const NormalOptions& options = {});

}  // namespace seampath::cloud
