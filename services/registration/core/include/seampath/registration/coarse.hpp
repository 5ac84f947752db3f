#pragma once
// Optional coarse alignment before ICP, for a workpiece placed far from nominal (issue 5 step 1):
// FPFH features (Rusu 2009) on voxel-downsampled clouds and PCL's SampleConsensusPrerejective
// (Buch 2013). PCL stays inside the .cpp. The result seeds register_icp; it is not a final pose.
#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/errors.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

struct CoarseOptions {
  double voxel_mm = 0;            // downsampling; 0 = auto: 1/40 of the CAD sample's diagonal
  double feature_radius_mm = 0;   // FPFH support; 0 = 5 × voxel
  double inlier_mm = 0;           // a feature match is an inlier within this; 0 = 1.5 × voxel
  int max_iterations = 20000;     // RANSAC hypotheses
  int correspondence_randomness = 3;  // draw among this many nearest features
  double similarity = 0.9;        // edge-length ratio for pre-rejection of a sample
  double min_inlier_fraction = 0.25;  // of the downsampled CAD sample, else found = false
  unsigned threads = 0;           // feature threads; 0 = one per core
};

struct CoarseResult {
  bool found = false;
  Eigen::Isometry3d T_scan_cad = Eigen::Isometry3d::Identity();  // = T_init when not found
  double inlier_fraction = 0;
  std::size_t cad_points = 0, scan_points = 0;  // after downsampling
  double ms = 0;
  std::string message;
};

// T_init: the nominal guess, applied to the CAD sample before matching. Errors: those of the
// inputs (empty, non-finite, non-rigid T_init, invalid options).
tl::expected<CoarseResult, Error> coarse_align(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                               const Eigen::Isometry3d& T_init = Eigen::Isometry3d::Identity(),
                                               const CoarseOptions& options = {});

}  // namespace seampath::registration
