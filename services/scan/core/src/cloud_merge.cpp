// Patch merge (DESIGN.md §4: T_base_patch = robot_pose · hand_eye), then voxel averaging
// (cloud::voxel_downsample).
#include "seampath/scan/cloud_merge.hpp"

#include <algorithm>
#include <cmath>

#include "cloud_icp.hpp"
#include "seampath/cloud/downsample.hpp"
#include "seampath/cloud/normals.hpp"

namespace seampath::scan {
namespace {

void append(geom::PointCloud& to, const geom::PointCloud& from) {
  to.points.insert(to.points.end(), from.points.begin(), from.points.end());
  to.normals.insert(to.normals.end(), from.normals.begin(), from.normals.end());
}

}  // namespace

MergeResult merge(const std::vector<Patch>& patches, const MergeOptions& options) {
  MergeResult result;
  geom::PointCloud merged;  // base frame, the union of the patches so far
  for (std::size_t k = 0; k < patches.size(); ++k) {
    geom::PointCloud cloud = patches[k].cloud;
    // Estimated in the patch frame, where the default viewpoint (origin) is the sensor.
    if (!cloud.has_normals()) cloud::estimate_normals(cloud, options.normals);
    transform_in_place(cloud, patches[k].T_base_patch);

    PatchReport report;
    if (options.refine_icp && k > 0 && !merged.points.empty()) {
      report.refined = true;
      const detail::IcpOutcome icp = detail::icp_generalized(cloud, merged, options.icp);
      report.converged = icp.converged;
      report.fitness_mm2 = icp.fitness_mm2;
      if (icp.converged) {
        report.correction = icp.T_target_source;
        transform_in_place(cloud, report.correction);
      }
    }
    result.patches.push_back(report);
    append(merged, cloud);
  }
  if (!merged.has_normals()) merged.normals.clear();  // some patch had < 3 points
  result.cloud = cloud::voxel_downsample(merged, options.voxel_mm);
  return result;
}

}  // namespace seampath::scan
