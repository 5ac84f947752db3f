#pragma once
// Internal: the one entry point into PCL registration, so that only cloud_icp.cpp pays the
// compile time of PCL's ICP headers (~13 s) and no PCL type reaches other files.
#include <Eigen/Geometry>

#include "seampath/geometry/types.hpp"
#include "seampath/scan/cloud_merge.hpp"

namespace seampath::scan::detail {

struct IcpOutcome {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;  // as PCL reports it (reaching max_iterations counts as converged)
  double fitness_mm2 = 0;  // mean squared distance of the pairs within max_correspondence_mm
};

// Generalized ICP of `source` onto `target`, both in the same frame; starts from identity.
IcpOutcome icp_generalized(const geom::PointCloud& source, const geom::PointCloud& target,
                           const IcpOptions& options);

}  // namespace seampath::scan::detail
