#pragma once
// Private: how far the scan's noise leaves a translated control point uncertain across its seam.
#include "seampath/registration/control_points.hpp"
#include "seampath/registration/icp.hpp"

namespace seampath::registration::detail {

// The covariance of cp.translated (mm²): the local fit's (cp.covariance) plus what the pose's
// own uncertainty moves the point by where the local fit does not measure it: in the plane for a
// plane's crossing (along the corner line for a seam's point, which is along the seam). The pose's covariance comes from
// the conditioning (σ²/(Σw·λ) per direction); its weak directions are left out, since verify
// reports those on their own (unconstrained).
Eigen::Matrix3d point_covariance(const TranslatedControlPoint& cp, const Conditioning& cond);

// 1σ of that covariance across the seam: its largest spread perpendicular to the tangent.
double across_seam_sigma(const Eigen::Matrix3d& covariance, const geom::Vec3& tangent);

}  // namespace seampath::registration::detail
