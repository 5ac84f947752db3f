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
};

struct ResidualStats {
  double mean_mm = 0, median_mm = 0, p95_mm = 0, max_mm = 0;
  double rmse_mm = 0;  // sqrt(mean d²)
};

struct SurfaceResiduals {
  std::vector<double> distance_mm;  // per sample point, in input order; NaN where excluded
  std::size_t used = 0;
  std::size_t excluded = 0;
  double coverage = 0;  // used / points
  ResidualStats stats;  // over the used points (all zero when none)
};

// points: the CAD sample in CAD coordinates; T_scan_cad applied here. Errors: empty_input,
// non_finite (point or transform), non_rigid_transform, invalid_options (gate ≤ 0).
tl::expected<SurfaceResiduals, Error> surface_residuals(const std::vector<geom::Vec3>& points,
                                                        const Eigen::Isometry3d& T_scan_cad,
                                                        const ScanSurface& scan,
                                                        const ResidualOptions& options = {});

// Stats of a list of non-negative distances (NaN entries skipped): also used for local RMSE.
ResidualStats residual_stats(const std::vector<double>& distances_mm);

}  // namespace seampath::registration
