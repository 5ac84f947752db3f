// Patch refinement via PCL's Generalized ICP (plane-to-plane, Segal et al. 2009). Chosen over
// point-to-plane ICP on purpose: PCL's linear point-to-plane solver inverts AᵀA, singular for a
// planar overlap (a flat weld table), giving NaN; its LM variant does not fail but drifts freely
// in-plane (3° of spin measured on a plane patch). GICP's covariances keep a small in-plane
// weight, so on a plane it holds the in-plane pose and corrects only what the data fixes.
// GICP estimates its own local covariances; the patches' normals are not used here.
// GCC 12 false positive: -Warray-bounds on Eigen's umeyama (SSE load of a Vector3f), which PCL's
// ICP instantiates for its default SVD estimator. Middle-end warnings ignore the system-header
// marking, so it is silenced for this translation unit only, before the first
// include (the warning is checked at the location in xmmintrin.h).
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "cloud_icp.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>

namespace seampath::scan::detail {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL works in float; coordinates are shifted by `origin` first so that clouds far from the
// base origin (a cell is metres across) keep sub-micrometre resolution.
Cloud::Ptr to_pcl(const geom::PointCloud& c, const geom::Vec3& origin) {
  auto out = pcl::make_shared<Cloud>();
  out->resize(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const geom::Vec3 p = c.points[i] - origin;
    pcl::PointXYZ& q = (*out)[i];
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
  }
  return out;
}

}  // namespace

IcpOutcome icp_generalized(const geom::PointCloud& source, const geom::PointCloud& target,
                           const IcpOptions& options) {
  IcpOutcome out;
  // GICP fits a covariance to each point's 20 nearest neighbours; fewer points cannot work.
  constexpr std::size_t kMinPoints = 20;
  if (source.points.size() < kMinPoints || target.points.size() < kMinPoints) return out;
  geom::Vec3 origin = geom::Vec3::Zero();
  for (const geom::Vec3& p : target.points) origin += p;
  origin /= static_cast<double>(target.points.size());

  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(to_pcl(source, origin));
  icp.setInputTarget(to_pcl(target, origin));
  icp.setMaxCorrespondenceDistance(options.max_correspondence_mm);
  icp.setMaximumIterations(options.max_iterations);
  // PCL compares the squared translation step against this threshold.
  icp.setTransformationEpsilon(options.translation_epsilon_mm * options.translation_epsilon_mm);
  icp.setEuclideanFitnessEpsilon(options.fitness_epsilon_mm2);
  Cloud aligned;
  icp.align(aligned);

  const Eigen::Matrix4d T_shifted = icp.getFinalTransformation().cast<double>();
  if (!icp.hasConverged() || !T_shifted.allFinite()) return out;
  // Undo the shift: p_t = T_s·(p_s − o) + o.
  Eigen::Isometry3d T_s(T_shifted);
  out.T_target_source = Eigen::Translation3d(origin) * T_s * Eigen::Translation3d(-origin);
  out.converged = true;
  out.fitness_mm2 = icp.getFitnessScore(options.max_correspondence_mm);
  return out;
}

}  // namespace seampath::scan::detail
