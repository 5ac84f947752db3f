// bench_cad_visible [runs=5] [N=708]: sample_visible_surface on an N×N-vertex noisy height field
// (2·(N−1)² triangles, ~1M by default) seen by a 1024×1024 perspective camera, 20,000 samples.
// Prints the median of `runs` for 1 and 2 threads: total with the depth image, sampling alone
// (want_depth_image = false), and the depth image as their difference. Goal: total < 100 ms.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/cad/visible_surface.hpp"

namespace {

using seampath::geom::Vec3;
namespace cad = seampath::cad;

double hash_noise(std::uint64_t i) {  // splitmix64 → [−1, 1): deterministic on every platform
  i += 0x9E3779B97F4A7C15ull;
  i = (i ^ (i >> 30)) * 0xBF58476D1CE4E5B9ull;
  i = (i ^ (i >> 27)) * 0x94D049BB133111EBull;
  return static_cast<double>((i ^ (i >> 31)) >> 11) * 0x1.0p-52 - 1.0;
}

// 1000 × 1000 mm, waves of ±20 mm plus ±0.5 mm noise: occlusion between the waves is real.
seampath::geom::TriangleMesh height_field(int n) {
  seampath::geom::TriangleMesh mesh;
  const double step = 1000.0 / (n - 1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = c * step, y = r * step;
      const double z = 20 * std::sin(x / 50) * std::cos(y / 70) + 0.5 * hash_noise(static_cast<std::uint64_t>(r * n + c));
      mesh.vertices.emplace_back(x, y, z);
    }
  for (int r = 0; r + 1 < n; ++r)
    for (int c = 0; c + 1 < n; ++c) {
      const int i = r * n + c;
      mesh.triangles.emplace_back(i, i + 1, i + n + 1);
      mesh.triangles.emplace_back(i, i + n + 1, i + n);
    }
  return mesh;
}

// OpenCV camera at `eye` looking at `target`: z forward, x = z × up (right), y = z × x (down).
seampath::geom::Pose look_at(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized(), x = z.cross(Vec3::UnitZ()).normalized(), y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  return {eye, Eigen::Quaterniond(R)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const int n = argc > 2 ? std::max(2, std::atoi(argv[2])) : 708;
  auto t0 = std::chrono::steady_clock::now();
  const auto mesh = height_field(n);
  std::printf("mesh: %zu vertices, %zu triangles (%.0f ms)\n", mesh.vertices.size(), mesh.triangles.size(), ms_since(t0));
  t0 = std::chrono::steady_clock::now();
  const seampath::raycast::RayScene scene(mesh);
  std::printf("RayScene build: %.0f ms\n", ms_since(t0));

  cad::PerspectiveView camera;
  camera.pose = look_at(Vec3(500, -300, 600), Vec3(500, 450, 0));
  camera.fx = camera.fy = 800;
  camera.cx = camera.cy = 511.5;
  camera.width = camera.height = 1024;
  cad::VisibilityOptions options;
  options.view = camera;
  options.max_points = 20000;

  for (unsigned threads : {1u, 2u}) {
    options.threads = threads;
    std::vector<double> total, sampling;
    std::size_t points = 0;
    double area = 0;
    for (int k = 0; k < runs; ++k) {
      for (bool depth : {true, false}) {
        options.want_depth_image = depth;
        t0 = std::chrono::steady_clock::now();
        const auto result = cad::sample_visible_surface(scene, mesh, options);
        (depth ? total : sampling).push_back(ms_since(t0));
        if (!result) {
          std::printf("error: %s\n", result.error().message.c_str());
          return 1;
        }
        points = result->samples.points.size();
        area = result->visible_area_mm2;
      }
    }
    const double t = median(total), s = median(sampling);
    std::printf("threads %u: total %.1f ms (depth image ≈ %.1f ms, sampling %.1f ms), median of %d; %zu points, "
                "visible area %.0f mm²\n", threads, t, t - s, s, runs, points, area);
  }
  return 0;
}
