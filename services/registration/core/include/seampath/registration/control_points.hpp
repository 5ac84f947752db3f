#pragma once
// Paper §6: each registered weld point T·p2 moved along its registered approach vector T·u onto
// the scanned surface (the line through it, both directions, nearest crossing within the search
// distance), the approach and retreat points moved with it, the tool orientation rotated by T.
// Control points are path::ControlPointFrames, as path::build_path produces them.
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/path/tool_frames.hpp"
#include "seampath/geometry/types.hpp"
#include "seampath/registration/errors.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {

struct ControlPointOptions {
  double search_mm = 20;  // largest |t| along u (beyond the correction cap, so that a large
                          // correction is measured and flagged rather than reported missed)
  // The local surface fitted to the scan points around each line (ScanSurface::intersect_line);
  // radius_mm 0: the scan's spacing.
  cloud::LineProbeOptions probe{.radius_mm = 0};
};

struct TranslatedControlPoint {
  bool missed = true;          // no scan surface crossed within search_mm
  std::string miss_reason;     // why, when missed
  bool on_seam = false;        // moved to the corner line of two planes fitted to the scan
  bool on_model_faces = false; // measured with the CAD's faces there moved onto the scan (its points fixed no plane)
  double lateral_mm = 0;       // on a seam: its distance from the registered approach line
  geom::Vec3 cad = geom::Vec3::Zero();         // p2 as given
  geom::Vec3 registered = geom::Vec3::Zero();  // T·p2
  geom::Vec3 translated = geom::Vec3::Zero();  // on the scan (= registered when missed)
  double deviation_mm = 0;     // |translated − registered|
  double offset_mm = 0;        // signed, along the registered unit u (+: further along u)
  geom::Vec3 approach = geom::Vec3::Zero();    // T·approach moved by translated − registered
  geom::Vec3 retreat = geom::Vec3::Zero();
  geom::Vec3 u = geom::Vec3::Zero();           // registered unit approach direction
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // R_T · frame, w ≥ 0
  geom::Vec3 surface_normal = geom::Vec3::Zero();  // scan normal at the hit
  // Of translated, mm², from the scan's noise in the local fit (LineHit::covariance); verify adds
  // the registration's share and reports uncertainty_mm, its 1σ across the seam.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // On a seam with one face where the registered CAD has it (LineHit::registered_normal/gain):
  // verify adds that face's share of the pose's covariance.
  geom::Vec3 registered_normal = geom::Vec3::Zero();
  geom::Vec3 registered_gain = geom::Vec3::Zero();
  double uncertainty_mm = 0;
};

// Errors: non_rigid_transform / non_finite (field "transform"), invalid_options (search ≤ 0),
// non_finite or zero u (field "control_points[k]").
// faces_at (optional): control point k's registered CAD faces, asked once a point; the point is
// measured on those faces moved onto the scan (ScanSurface::intersect_line_on_faces) where the
// scan's points around its line fix no plane, where their one plane lies off the faces' seam,
// or where the faces' seam agrees with the scan's own fit and is the less noisy.
using FacesAt = std::function<std::vector<ModelFace>(std::size_t k)>;
tl::expected<std::vector<TranslatedControlPoint>, Error> translate_control_points(
    std::span<const path::ControlPointFrames> points, const Eigen::Isometry3d& T_scan_cad,
    const ScanSurface& scan, const ControlPointOptions& options = {}, const FacesAt& faces_at = {});

}  // namespace seampath::registration
