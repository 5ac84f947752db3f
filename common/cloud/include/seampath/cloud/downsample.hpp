#pragma once
// Voxel averaging of a point cloud (scan merging, coarse alignment).
#include "seampath/geometry/types.hpp"

namespace seampath::cloud {

// Averages the points (and re-normalised normals, when present) in each voxel of edge voxel_mm.
// Output order is deterministic (first occurrence of each voxel).
geom::PointCloud voxel_downsample(const geom::PointCloud& cloud, double voxel_mm);

}  // namespace seampath::cloud
