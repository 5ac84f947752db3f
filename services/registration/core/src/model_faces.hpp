#pragma once
// Private: the registered CAD's faces at a control point, for ScanSurface::intersect_line_on_faces.
#include <vector>

#include <Eigen/Geometry>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration::detail {

// The faces of the CAD sample (CAD frame, with normals) at the CAD point p2, registered by T:
// the face of the sample point nearest p2, then that of the nearest one whose normal differs from
// it by more than 20° (a seam's two plates); each face is the plane through its sample points
// within radius_mm of p2 whose normals agree with it within 20° and that lie within 1 mm of its
// nearest sample's plane (not a parallel face beside it), with their mean normal. At most
// two; none without normals or without 5 points a face.
std::vector<ModelFace> model_faces_at(const geom::Vec3& p2, const geom::PointCloud& cad_sample,
                                      const Eigen::Isometry3d& T, double radius_mm = 15);

}  // namespace seampath::registration::detail
