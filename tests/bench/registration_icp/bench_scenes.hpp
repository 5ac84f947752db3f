#pragma once
// Scenes of bench_registration_icp: a CAD sample, a scan and the true transform between them.
#include <string>

#include <Eigen/Geometry>

#include "seampath/geometry/types.hpp"

namespace seampath::bench {

struct IcpScene {
  std::string name;
  geom::PointCloud cad_sample;  // source, with normals
  geom::PointCloud scan;        // target, with normals
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();   // scan ← CAD
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  double max_correspondence_mm = 5;
};

// The welded tee (tests/data/weld_tee CAD) on a table plane, displaced by a known T (3°, 10 mm):
// a visible-surface sample of the CAD at its nominal pose (cad core, perspective view,
// cad_points samples) against an organised width×height ray-cast scan of the displaced tee and the
// table (σ = 0.05 mm along each ray, normals from the hit triangles).
IcpScene tee_on_table(const std::string& data_dir, std::size_t cad_points, int width, int height);

// Two real Stanford bunny range scans (bun045 onto bun000, both in mm) with the truth from
// bun.conf; PCA normals; the initial guess is the truth perturbed by 5° and 5 mm.
IcpScene bunny_pair(const std::string& data_dir);

// Rotation error (deg) and translation error at the CAD sample's centroid (mm) of T against truth.
struct PoseError {
  double deg = 0, mm = 0;
};
PoseError pose_error(const IcpScene& scene, const Eigen::Isometry3d& T);

}  // namespace seampath::bench
