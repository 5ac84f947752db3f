#pragma once
// Image simulator of the parallel stripe scanner (DESIGN.md §4): one camera ray per pixel centre,
// first hit on a mesh, stripe light from the light-plane coordinate of the hit, projector shadow,
// blur, ambient, noise, 8-bit saturation. Ground truth per pixel for testing the decoder.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/geometry/primitives.hpp"
#include "seampath/geometry/types.hpp"
#include "seampath/scan/scanner_model.hpp"

namespace seampath::scan {

struct SimulationOptions {
  // Full width at half maximum of a stripe on the image, in rows (measured across the stripe).
  double stripe_width_px = 4.0;
  double amplitude = 200.0;  // peak stripe light above ambient, grey levels
  double ambient = 10.0;     // everywhere, also on the background and in shadow
  double blur_sigma_px = 0.0;   // optional isotropic Gaussian blur of the lit image (0 = none)
  double noise_sigma = 0.0;     // additive Gaussian noise, grey levels
  std::uint64_t seed = 1;
  // Pose of the mesh in S (S ← mesh); identity when the mesh is already given in S.
  std::optional<Eigen::Isometry3d> T_S_mesh;
  unsigned threads = 1;  // ray casting threads (0 = one per core)
};

struct SimulatedScan {
  int width = 0, height = 0;
  std::vector<std::uint8_t> image;   // width×height, row-major, 8-bit grey
  std::vector<double> depth;         // ground-truth d = Dp − x per pixel, NaN where no hit
  std::vector<geom::Vec3> point_S;   // ground-truth surface point in S, NaN where no hit
  std::vector<std::uint8_t> lit;     // 1 where the projector sees the hit point
  [[nodiscard]] std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col);
  }
};

// Throws std::invalid_argument for an invalid calibration (see validate()).
SimulatedScan simulate(const geom::TriangleMesh& mesh, const Calibration& calib, const SimulationOptions& opt = {});

// True depth at a sub-pixel row of a column: on a plane 1/d is affine in (v, h), so 1/d is
// interpolated linearly between the two neighbouring pixel centres. NaN where either has no hit
// or their depths differ by more than max_step_mm (an edge: no plane to interpolate on).
double true_depth_at(const SimulatedScan& sim, double row, int col, double max_step_mm = 0.5);

// Test scenes: an axis-aligned box (geom::box_mesh) and a quad in the plane x = x0 facing +x
// (towards the scanner), y ∈ [y0, y1], z ∈ [z0, z1] (plane_mesh below).
using geom::box_mesh;
// The example scanner of the tests, benchmarks and demo: Ds 150, Dp 400, W 4 mm, P 1/1400,
// 1280×1024, stripes n ∈ [10, 70] (all 61 on the image at d ≈ 400), depth range 300–500 mm.
Calibration example_calibration();
geom::TriangleMesh plane_mesh(double x0, double y0, double y1, double z0, double z1);

}  // namespace seampath::scan
