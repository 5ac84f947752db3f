// Open3D 0.16's RegistrationICP with TransformationEstimationPointToPlane (OpenMP inside).
#include <chrono>

#include <omp.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include "icp_peers.hpp"

namespace seampath::bench {
namespace {

open3d::geometry::PointCloud to_open3d(const geom::PointCloud& c) {
  open3d::geometry::PointCloud out;
  out.points_.assign(c.points.begin(), c.points.end());
  out.normals_.assign(c.normals.begin(), c.normals.end());
  return out;
}

IcpRun open3d_point_to_plane(const IcpProblem& pb, int iterations, int threads) {
  namespace reg = open3d::pipelines::registration;
  omp_set_num_threads(threads);
  const auto src = to_open3d(*pb.source), tgt = to_open3d(*pb.target);
  const auto t0 = std::chrono::steady_clock::now();
  // relative_fitness and relative_rmse 0: run the full budget.
  const auto result = reg::RegistrationICP(src, tgt, pb.max_correspondence_mm, pb.initial.matrix(),
                                           reg::TransformationEstimationPointToPlane(),
                                           reg::ICPConvergenceCriteria(0.0, 0.0, iterations));
  IcpRun r;
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.T.matrix() = result.transformation_;
  r.iterations = iterations;
  return r;
}

}  // namespace

std::vector<IcpPeer> open3d_icp_peers() {
  return {{"Open3D RegistrationICP (point-to-plane)", true, &open3d_point_to_plane}};
}

}  // namespace seampath::bench
