#pragma once
// The registration service on an ephemeral port with a private artifact directory, and a
// synthetic welded part: four plates (a base, two walls meeting it at right angles, and a shelf
// 40 mm above the base), sampled as a CAD sample and, on another grid, as a scan moved by a
// known T (1°, 2 mm), as a cloud or a triangulated scanned mesh.
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "compute_service_test.hpp"

namespace seampath::contract {

class RegistrationContract : public ComputeServiceTest {
 protected:
  RegistrationContract() : ComputeServiceTest("registration") {}
  std::string store(const std::string& bytes, const std::string& type = "application/x-ply") {
    return ComputeServiceTest::store(bytes, type);
  }
};

// A rectangle origin + s·a + t·b (s, t in [0, 1]); its normal a × b / |a × b|.
struct Plate {
  geom::Vec3 origin, a, b;
  geom::Vec3 normal() const { return a.cross(b).normalized(); }
};

// Base z = 0, walls x = 0 and y = 0 (80 mm high), shelf z = 40 over x ∈ [120, 200], y ∈ [60, 100];
// `shelf_z` moves the shelf along its normal (a deformed part).
inline std::vector<Plate> plates(double shelf_z = 40) {
  return {{{0, 0, 0}, {200, 0, 0}, {0, 100, 0}},
          {{0, 0, 0}, {0, 100, 0}, {0, 0, 80}},
          {{0, 0, 0}, {0, 0, 80}, {200, 0, 0}},
          {{120, 60, shelf_z}, {80, 0, 0}, {0, 40, 0}}};
}

// Grid samples every `step` mm from `offset` mm in, with the plates' normals.
inline geom::PointCloud sample(const std::vector<Plate>& parts, double step, double offset) {
  geom::PointCloud cloud;
  for (const Plate& p : parts) {
    const double la = p.a.norm(), lb = p.b.norm();
    for (double s = offset; s < la; s += step) {
      for (double t = offset; t < lb; t += step) {
        cloud.points.push_back(p.origin + p.a * (s / la) + p.b * (t / lb));
        cloud.normals.push_back(p.normal());
      }
    }
  }
  return cloud;
}

// Each plate as a grid of (n + 1)² vertices and 2n² triangles (counter-clockwise about its normal).
inline geom::TriangleMesh triangulate(const std::vector<Plate>& parts, int n) {
  geom::TriangleMesh mesh;
  for (const Plate& p : parts) {
    const int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) mesh.vertices.push_back(p.origin + p.a * (double(i) / n) + p.b * (double(j) / n));
    auto v = [&](int i, int j) { return base + i * (n + 1) + j; };
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        mesh.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
        mesh.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
      }
    }
  }
  return mesh;
}

// The known displacement of the scan: 1° about a skew axis through the corner, 2 mm.
inline Eigen::Isometry3d known_T() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d(0.36, 0.48, 0.8).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.2, -1.0, 1.2).normalized() * 2.0;
  return T;
}

// Rotation (deg) and translation (mm) between two transforms.
inline std::array<double, 2> pose_error(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  const Eigen::Isometry3d D = A.inverse() * B;
  return {Eigen::AngleAxisd(D.linear()).angle() * 180 / std::numbers::pi, (A.translation() - B.translation()).norm()};
}

// The vertices of a binary PLY whose vertex properties are all float32 (`floats` per vertex).
inline std::vector<std::vector<float>> ply_rows(const std::string& ply, std::size_t floats) {
  const std::size_t header = ply.find("end_header\n") + 11;
  std::vector<std::vector<float>> rows((ply.size() - header) / (floats * sizeof(float)), std::vector<float>(floats));
  for (std::size_t i = 0; i < rows.size(); ++i) std::memcpy(rows[i].data(), ply.data() + header + i * floats * sizeof(float), floats * sizeof(float));
  return rows;
}

}  // namespace seampath::contract
