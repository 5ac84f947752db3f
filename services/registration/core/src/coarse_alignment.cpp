// Coarse alignment: voxel-downsample both clouds (cloud::voxel_downsample), PCA normals
// (cloud::estimate_normals), FPFH, then SampleConsensusPrerejective. Only this file sees PCL.
// GCC 12 false positive -Warray-bounds in Eigen's umeyama (SSE load of a Vector3f), instantiated
// by PCL's SVD estimator: silenced for this translation unit only, as in scan's cloud_icp.cpp.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include "seampath/registration/coarse.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <pcl/features/fpfh_omp.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

#include "seampath/registration/icp.hpp"
#include "seampath/cloud/downsample.hpp"
#include "seampath/cloud/normals.hpp"
#include "validation.hpp"

namespace seampath::registration {
namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

Cloud::Ptr to_pcl(const geom::PointCloud& c) {
  auto out = std::make_shared<Cloud>();
  out->reserve(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    pcl::PointNormal p;
    p.x = static_cast<float>(c.points[i].x()), p.y = static_cast<float>(c.points[i].y()), p.z = static_cast<float>(c.points[i].z());
    const geom::Vec3 n = c.has_normals() ? c.normals[i] : geom::Vec3::UnitZ();
    p.normal_x = static_cast<float>(n.x()), p.normal_y = static_cast<float>(n.y()), p.normal_z = static_cast<float>(n.z());
    out->push_back(p);
  }
  return out;
}

// Downsampled, with normals from the downsampled neighbourhood (the FPFH needs consistent ones).
geom::PointCloud prepare(const geom::PointCloud& in, double voxel, const geom::Vec3& viewpoint) {
  geom::PointCloud c = cloud::voxel_downsample(geom::PointCloud{in.points, {}}, voxel);
  cloud::estimate_normals(c, {.k_neighbours = 10, .viewpoint = viewpoint});
  return c;
}

Features::Ptr fpfh(const Cloud::Ptr& cloud, double radius, unsigned threads) {
  pcl::FPFHEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> est;
  est.setNumberOfThreads(threads ? threads : std::max(1u, std::thread::hardware_concurrency()));
  est.setInputCloud(cloud);
  est.setInputNormals(cloud);
  est.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
  est.setRadiusSearch(radius);
  auto out = std::make_shared<Features>();
  est.compute(*out);
  return out;
}

}  // namespace

tl::expected<CoarseResult, Error> coarse_align(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                               const Eigen::Isometry3d& T_init, const CoarseOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (auto ok = detail::validate_points(cad_sample.points, 10, "cad_sample.points"); !ok) return tl::unexpected(ok.error());
  if (auto ok = validate_rigid(T_init, "initial_transform"); !ok) return tl::unexpected(ok.error());
  if (!(o.voxel_mm >= 0) || !(o.feature_radius_mm >= 0) || !(o.inlier_mm >= 0) || o.max_iterations < 1)
    return tl::unexpected(Error{ErrorCode::invalid_options, "coarse", "coarse alignment options must be >= 0"});
  const geom::PointCloud moved = geom::transformed(cad_sample, T_init);
  const double voxel = o.voxel_mm > 0 ? o.voxel_mm : moved.bbox().extent().norm() / 40;
  // Normals face away from the scan's centre side consistently enough for FPFH: orient both
  // towards a point far above the clouds' common centre.
  const geom::Vec3 view = scan.bounds().center() + geom::Vec3(0, 0, 1e6);
  const geom::PointCloud src = prepare(moved, voxel, view), dst = prepare(scan.cloud(), voxel, view);
  const Cloud::Ptr src_pcl = to_pcl(src), dst_pcl = to_pcl(dst);
  const double radius = o.feature_radius_mm > 0 ? o.feature_radius_mm : 5 * voxel;
  const Features::Ptr src_f = fpfh(src_pcl, radius, o.threads), dst_f = fpfh(dst_pcl, radius, o.threads);

  pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> ransac;
  ransac.setInputSource(src_pcl);
  ransac.setSourceFeatures(src_f);
  ransac.setInputTarget(dst_pcl);
  ransac.setTargetFeatures(dst_f);
  ransac.setMaximumIterations(o.max_iterations);
  ransac.setNumberOfSamples(3);
  ransac.setCorrespondenceRandomness(o.correspondence_randomness);
  ransac.setSimilarityThreshold(static_cast<float>(o.similarity));
  ransac.setMaxCorrespondenceDistance(o.inlier_mm > 0 ? o.inlier_mm : 1.5 * voxel);
  ransac.setInlierFraction(static_cast<float>(o.min_inlier_fraction));
  Cloud aligned;
  ransac.align(aligned);

  CoarseResult r;
  r.cad_points = src.points.size();
  r.scan_points = dst.points.size();
  r.inlier_fraction = src.points.empty() ? 0
                                         : static_cast<double>(ransac.getInliers().size()) /
                                               static_cast<double>(src.points.size());
  r.found = ransac.hasConverged();
  Eigen::Isometry3d T_coarse = Eigen::Isometry3d::Identity();
  const Eigen::Matrix4d M = ransac.getFinalTransformation().cast<double>();
  T_coarse.linear() = Eigen::Quaterniond(M.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
  T_coarse.translation() = M.topRightCorner<3, 1>();
  r.T_scan_cad = r.found ? T_coarse * T_init : T_init;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %.0f%% of %zu CAD features are inliers (voxel %.2f mm)",
                r.found ? "coarse pose found" : "no coarse pose", 100 * r.inlier_fraction, r.cad_points, voxel);
  r.message = buf;
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace seampath::registration
