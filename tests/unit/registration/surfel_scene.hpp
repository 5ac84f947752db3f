#pragma once
// The scene of the surfel tests (surfel_*_synthetic_test.cpp): dense scans reduced to surfels on
// the plate part of icp_synthetic_test.cpp, a ~400k-point scan with normals seen along kView,
// moved by a known T, Gaussian noise σ = 0.05 mm per coordinate; built once per test binary.
// The expectations of those tests come from the geometry (the CAD mesh and its axis-aligned
// faces, the noise level, the known pose), from the queries' own contract (a hint never changes
// a match) and, for the query rule, from a brute-force evaluation of it, not from the code under
// test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "seampath/registration/scan_surface.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration::test {

using geom::Vec3;
using Clock = std::chrono::steady_clock;

// As icp_synthetic_test.cpp: the base top, the web's −y side, the gusset's −x side, the plate tops.
inline const Vec3 kView(0.35, 0.45, -1);
inline constexpr double kSigma = 0.05;

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// CAD-frame samples with normals → scan frame: T·p + N(0, σ²) per coordinate, normals R·n.
inline geom::PointCloud scan_with_normals(const geom::PointCloud& cad, const Eigen::Isometry3d& T, double sigma,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0, sigma);
  geom::PointCloud out;
  out.points.reserve(cad.points.size());
  out.normals.reserve(cad.points.size());
  for (std::size_t i = 0; i < cad.points.size(); ++i) {
    const Vec3 noise = sigma > 0 ? Vec3(N(rng), N(rng), N(rng)) : Vec3::Zero();
    out.points.push_back(T * cad.points[i] + noise);
    out.normals.push_back(T.linear() * cad.normals[i]);
  }
  return out;
}

// Which of +x, −x, +y, −y, +z, −z (0..5) a normal is nearest, and its angle (deg) to that axis.
inline std::pair<int, double> nearest_axis(const Vec3& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  const double c = std::min(1.0, std::abs(n[axis]) / n.norm());
  return {2 * axis + (n[axis] < 0 ? 1 : 0), std::acos(c) * 180 / std::numbers::pi};
}

inline geom::Aabb box_of(const std::vector<Vec3>& pts) {
  geom::Aabb b;
  for (const Vec3& p : pts) b.min = b.min.cwiseMin(p), b.max = b.max.cwiseMax(p);
  return b;
}

inline ScanSurface must(tl::expected<ScanSurface, Error> s) {
  if (!s) throw std::runtime_error("ScanSurface: " + s.error().message);
  return std::move(*s);
}

inline ScanSurfaceOptions no_surfels() {
  ScanSurfaceOptions o;
  o.surfel_min_points = 0;
  return o;
}

struct DenseScene {
  geom::TriangleMesh mesh = test::plate_part();
  Eigen::Isometry3d T_true = test::make_pose(Vec3(1, 2, 3), 4.0, Vec3(12, -8, 13));
  geom::PointCloud cad_dense = test::visible_sample(mesh, kView, 400000, 11);  // CAD frame, with normals
  geom::PointCloud scan = scan_with_normals(cad_dense, T_true, kSigma, 12);
  geom::PointCloud cad = test::visible_sample(mesh, kView, 40000, 13);  // the ICP sample
  // Below surfel_min_points: used as points (with normals).
  geom::PointCloud sparse_scan = scan_with_normals(test::visible_sample(mesh, kView, 60000, 14), T_true, kSigma, 15);
  ScanSurface truth = must(ScanSurface::from_mesh(mesh));  // exact closest points on the CAD mesh
  ScanSurface surfels = must(ScanSurface::from_cloud(scan));
  ScanSurface points = must(ScanSurface::from_cloud(scan, no_surfels()));
  ScanSurface sparse = must(ScanSurface::from_cloud(sparse_scan));
};

inline DenseScene make_scene() {
  const auto t0 = Clock::now();
  DenseScene d;
  std::printf("dense scene: %zu scan points, %zu surfels (%.3f mm voxel), %zu CAD sample, %zu sparse scan: %.0f ms\n",
              d.scan.points.size(), d.surfels.surfel_count(), d.surfels.surfel_mm(), d.cad.points.size(),
              d.sparse_scan.points.size(), ms_since(t0));
  return d;
}

// Built once (~1 s): the scan, its surfaces and the CAD sample are shared by every surfel test.
inline const DenseScene& scene() {
  static const DenseScene s = make_scene();
  return s;
}

}  // namespace seampath::registration::test
