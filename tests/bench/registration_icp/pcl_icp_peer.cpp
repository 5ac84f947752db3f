// PCL 1.13's IterativeClosestPoint (point-to-point, SVD) and IterativeClosestPointWithNormals
// (point-to-plane, linear least squares); both single-threaded in this PCL.
#include <chrono>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "icp_peers.hpp"

namespace seampath::bench {
namespace {

template <typename Point>
typename pcl::PointCloud<Point>::Ptr to_pcl(const geom::PointCloud& c) {
  auto out = std::make_shared<pcl::PointCloud<Point>>();
  out->resize(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    Point& p = (*out)[i];
    p.x = float(c.points[i].x()), p.y = float(c.points[i].y()), p.z = float(c.points[i].z());
    if constexpr (std::is_same_v<Point, pcl::PointNormal>) {
      p.normal_x = float(c.normals[i].x()), p.normal_y = float(c.normals[i].y()), p.normal_z = float(c.normals[i].z());
    }
  }
  return out;
}

template <typename Icp, typename Point>
IcpRun run_pcl(const IcpProblem& pb, int iterations) {
  const auto src = to_pcl<Point>(*pb.source), tgt = to_pcl<Point>(*pb.target);
  const auto t0 = std::chrono::steady_clock::now();
  Icp icp;
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  icp.setMaxCorrespondenceDistance(pb.max_correspondence_mm);
  icp.setMaximumIterations(iterations);
  // Run the full budget: no transform-change or MSE-change stop.
  icp.setTransformationEpsilon(1e-30);
  icp.setTransformationRotationEpsilon(1.0 - 1e-16);
  icp.setEuclideanFitnessEpsilon(-1.0);
  icp.getConvergeCriteria()->setAbsoluteMSE(-1.0);
  pcl::PointCloud<Point> aligned;
  icp.align(aligned, pb.initial.matrix().cast<float>());
  IcpRun r;
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.T.matrix() = icp.getFinalTransformation().template cast<double>();
  r.iterations = iterations;
  return r;
}

IcpRun pcl_point_to_point(const IcpProblem& pb, int iterations, int) {
  return run_pcl<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>, pcl::PointXYZ>(pb, iterations);
}
IcpRun pcl_point_to_plane(const IcpProblem& pb, int iterations, int) {
  return run_pcl<pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal>, pcl::PointNormal>(pb, iterations);
}

}  // namespace

std::vector<IcpPeer> pcl_icp_peers() {
  return {{"PCL IterativeClosestPoint (point-to-point)", false, &pcl_point_to_point},
          {"PCL IterativeClosestPointWithNormals (point-to-plane)", false, &pcl_point_to_plane}};
}

}  // namespace seampath::bench
