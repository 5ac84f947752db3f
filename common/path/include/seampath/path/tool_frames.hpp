#pragma once
// DESIGN.md §3 and the paper's §3: per control point u = p2 − p1, q = p1(k+1) − p1(k) (the last
// point reuses the previous q); tool frame x ∥ u, y = q without its x component, z = x × y;
// the paper's angles (θ, φ, β) with R = Ry(−θ)·Rz(φ)·Rx(β).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"

namespace seampath::path {

struct PaperAngles {
  double theta = 0, phi = 0, beta = 0;  // radians
};

// R = Ry(−θ)·Rz(φ)·Rx(β), and its inverse (φ in [−π/2, π/2]; at φ = ±π/2, β = 0 by convention).
Eigen::Matrix3d rotation_from_angles(const PaperAngles& a);
PaperAngles angles_from_rotation(const Eigen::Matrix3d& R);

struct ControlPointInput {
  geom::Vec3 p1;  // approach point (bounding-box entry of the pick ray)
  geom::Vec3 p2;  // weld point (first hit on the mesh)
};

enum class ApproachMode { bbox, offset };

struct PathOptions {
  ApproachMode approach = ApproachMode::bbox;
  double offset_mm = 50;  // offset mode: approach and retreat at p2 − offset·x
};

struct ToolFrame {
  Eigen::Matrix3d rotation;     // columns: x, y, z of the tool in the base frame
  Eigen::Quaterniond quaternion;  // same rotation, w ≥ 0
  PaperAngles angles;
};

struct ControlPointFrames {
  geom::Vec3 approach;  // positions in the base frame, all with the same orientation
  geom::Vec3 weld;
  geom::Vec3 retreat;
  geom::Vec3 u;         // p2 − p1
  geom::Vec3 q;         // the direction used for y (reused from the previous point for the last)
  ToolFrame frame;
};

enum class PathErrorCode { no_points, zero_approach, duplicate_p1, q_parallel_to_u };

// Checked point by point in order (for point k: u, then q, then q ∥ u); the first failure wins.
//   zero_approach    index k: |p2 − p1| ≤ 1e-9 mm
//   duplicate_p1     index k + 1: the SECOND of two consecutive equal p1 (|q| ≤ 1e-9 mm)
//   q_parallel_to_u  index k: |q − (q·x)x| < 1e-9·|q|
//   no_points        index 0
struct PathError {
  PathErrorCode code;
  std::size_t index;  // the offending control point
  std::string message;
};

// A single point has no q: y is then the base axis least aligned with u (smallest |x| component,
// first on ties), orthogonalised; that axis is reported as its q.
tl::expected<std::vector<ControlPointFrames>, PathError> build_path(std::span<const ControlPointInput> points,
                                                                    const PathOptions& options);

}  // namespace seampath::path
