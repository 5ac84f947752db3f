#pragma once
// Issue 5 steps 1–5 in one call, for POST /v1/verify and the orchestrator: ICP, global
// residuals at the registered pose, control points moved onto the scan, local RMSE, verdict.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/registration/control_points.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/registration/verdict.hpp"

namespace seampath::registration {

struct VerifyOptions {
  IcpOptions icp;
  double residual_gate_mm = 0;  // global RMSE gate; 0 = icp.max_correspondence_mm
  ControlPointOptions control_points;
  VerdictOptions verdict;
  // One per control point, from the cad service's visible step (see unseen_reason()); a point
  // that is not "visible" is missed with that reason. May be empty.
  std::vector<std::string> control_point_visibility;
};

struct VerifyResult {
  IcpResult icp;
  SurfaceResiduals residuals;  // global, at icp.T_scan_cad
  std::vector<TranslatedControlPoint> control_points;
  VerdictResult verdict;       // flagged (not_registered) when ICP found no overlap
  double total_ms = 0;
};

tl::expected<VerifyResult, Error> verify(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                         std::span<const path::ControlPointFrames> control_points,
                                         const Eigen::Isometry3d& T_init = Eigen::Isometry3d::Identity(),
                                         const VerifyOptions& options = {});

}  // namespace seampath::registration
