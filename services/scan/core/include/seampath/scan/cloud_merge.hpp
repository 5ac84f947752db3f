#pragma once
// Merging scan patches into one cloud in the robot base frame (DESIGN.md §1 scan step, §4 last
// paragraph: T_base_patch = robot_pose · hand_eye). Optional ICP refinement of each patch
// against the union of the earlier ones, then voxel averaging (cloud::voxel_downsample). No PCL
// types leak out.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/cloud/normals.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::scan {

struct Patch {
  geom::PointCloud cloud;  // in the patch's own (scanner) frame, mm
  Eigen::Isometry3d T_base_patch = Eigen::Isometry3d::Identity();
};

struct IcpOptions {
  double max_correspondence_mm = 5.0;  // pairs farther apart are outliers
  int max_iterations = 50;
  double translation_epsilon_mm = 1e-4;  // convergence: change of the transform between steps
  double fitness_epsilon_mm2 = 1e-8;     // convergence: change of the mean squared error
};

struct MergeOptions {
  double voxel_mm = 1.0;  // <= 0: no downsampling
  bool refine_icp = false;
  IcpOptions icp;
  cloud::NormalOptions normals;  // used for patches without normals, in their own frame
};

struct PatchReport {
  // T_base_refined_base: the refined pose is correction · T_base_patch. Identity for patch 0,
  // without ICP, or when ICP did not converge (then the given pose is kept).
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  bool refined = false;  // ICP ran for this patch
  bool converged = false;
  double fitness_mm2 = 0;  // ICP mean squared distance of the pairs within max_correspondence
};

struct MergeResult {
  // Base frame, mm, with normals. With voxel_mm <= 0 it is the patches' points in patch order.
  geom::PointCloud cloud;
  std::vector<PatchReport> patches;  // one per input patch, same order
};

MergeResult merge(const std::vector<Patch>& patches, const MergeOptions& options = {});

}  // namespace seampath::scan
