#pragma once
// Global RMSE (paper §6, DESIGN.md §2: sqrt(mean d²)): each registered CAD sample point against
// the scanned surface (nearest point on the mesh, or distance to the local plane of the nearest
// scan points), points with no scan within the gate excluded and counted.
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/errors.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

struct ResidualOptions {
  double gate_mm = 10;  // no scan surface within this distance: excluded (outside the scanned area)
  unsigned threads = 0;
  // With the sample's normals (surface_residuals' `normals`): a match whose scan normal is more
  // than this far from the registered CAD normal lies on another face (on a sparse stripe scan
  // the nearest points of a web's foot can be the flange's) and is excluded like one outside the
  // scanned area. 180: no check.
  double max_normal_angle_deg = 60;
};

struct ResidualStats {
  double mean_mm = 0, median_mm = 0, p95_mm = 0, max_mm = 0;
  double rmse_mm = 0;  // sqrt(mean d²)
};

struct SurfaceResiduals {
  std::vector<double> distance_mm;  // per sample point, in input order; NaN where excluded
  // With normals: the scan's offset along the registered CAD normal (+: the scan lies outside
  // the CAD surface), per point; NaN where excluded; empty without normals.
  std::vector<double> offset_mm;
  std::size_t used = 0;
  std::size_t excluded = 0;
  double coverage = 0;  // used / points
  ResidualStats stats;  // over the used points (all zero when none)
};

// points: the CAD sample in CAD coordinates; T_scan_cad applied here. Errors: empty_input,
// non_finite (point or transform), non_rigid_transform, invalid_options (gate ≤ 0).
// normals: the sample's, one per point, or empty (then no normal check).
tl::expected<SurfaceResiduals, Error> surface_residuals(const std::vector<geom::Vec3>& points,
                                                        const Eigen::Isometry3d& T_scan_cad,
                                                        const ScanSurface& scan,
                                                        const ResidualOptions& options = {},
                                                        const std::vector<geom::Vec3>& normals = {});

// Stats of a list of non-negative distances (NaN entries skipped): also used for local RMSE.
ResidualStats residual_stats(const std::vector<double>& distances_mm);

}  // namespace seampath::registration
