#pragma once
// Test support (not a test): plate parts as meshes, CAD samples (visible from a direction, or the whole
// surface), simulated scans (visible part, known transform, Gaussian noise), file reading.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/geometry/types.hpp"

namespace seampath::registration::test {

// Appends the 12 triangles of an axis-aligned box (outward normals).
void add_box(geom::TriangleMesh& mesh, const geom::Vec3& min, const geom::Vec3& max);

// Base plate 200 × 150 × 10 (top at z = 0), a web plate along x (y ∈ [−5, 5], up to z = 80) and,
// unless `gusset` is false, a gusset across it at x ∈ [55, 65], y ≤ −5, up to z = 60. With the
// gusset three orthogonal plane families are seen; without it the part slides along the seam (x).
geom::TriangleMesh plate_part(bool gusset = true);

// Area-uniform samples visible along `direction` (cad::sample_visible_surface, orthographic).
geom::PointCloud visible_sample(const geom::TriangleMesh& mesh, const geom::Vec3& direction, std::size_t n,
                                std::uint64_t seed);
// Area-uniform samples over every triangle, back faces included (no visibility constraint).
geom::PointCloud whole_sample(const geom::TriangleMesh& mesh, std::size_t n, std::uint64_t seed);

// A simulated scan: keep(p) in CAD coordinates, then T·p + N(0, σ²) per coordinate; no normals.
geom::PointCloud make_scan(const geom::PointCloud& cad_frame_points, const Eigen::Isometry3d& T_scan_cad,
                           double sigma_mm, std::uint64_t seed,
                           const std::function<bool(const geom::Vec3&)>& keep = {});

Eigen::Isometry3d make_pose(const geom::Vec3& axis, double angle_deg, const geom::Vec3& translation_mm);

std::string read_file(const std::string& path);

}  // namespace seampath::registration::test
