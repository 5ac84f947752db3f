// Global RMSE (issue 5 point 2, paper eq. 12 with the root outside): "1,000,000 scan points against
// a 500,000-point model including tree build". The method's direction is the one timed against
// the goal: the ScanSurface (k-d tree, local planes on first use) is built over the 1 M scan
// points and the 500 k model (CAD sample) points are measured against it, as POST /v1/verify does.
// The reverse (a surface over the 500 k model, 1 M scan points as queries) is printed beside it.
// The process keeps freed memory as the services do (--keep-freed-mib, default 1024): each run
// after the first reuses mapped pages instead of faulting in fresh ones (~15 µs a page here).
//   bench_registration_rmse [repeats = 3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

#include "seampath/memory/keep_freed_memory.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace {

using namespace seampath;
using Clock = std::chrono::steady_clock;

// A gently curved sheet (±2 mm waves over 500 × 500 mm), the kind of surface a welded part shows.
geom::Vec3 surface_point(double x, double y) { return {x, y, 2 * std::sin(x / 30) * std::cos(y / 40)}; }
geom::Vec3 surface_normal(double x, double y) {
  const double dx = 2 * std::cos(x / 30) / 30 * std::cos(y / 40), dy = -2 * std::sin(x / 30) * std::sin(y / 40) / 40;
  return geom::Vec3(-dx, -dy, 1).normalized();
}

// An organised scan: a width × width grid, σ = 0.05 mm along the normal.
geom::PointCloud organised_scan(int width, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0, 0.05);
  geom::PointCloud c;
  const double step = 500.0 / width;
  for (int i = 0; i < width; ++i)
    for (int j = 0; j < width; ++j) {
      const double x = (i + 0.5) * step, y = (j + 0.5) * step;
      c.points.push_back(surface_point(x, y) + noise(rng) * surface_normal(x, y));
      c.normals.push_back(surface_normal(x, y));
    }
  return c;
}

// A model (CAD) sample: n points uniform over the sheet, exact.
geom::PointCloud model_sample(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 500);
  geom::PointCloud c;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = u(rng), y = u(rng);
    c.points.push_back(surface_point(x, y));
    c.normals.push_back(surface_normal(x, y));
  }
  return c;
}

// The same points ordered in 5 mm strips along x: the query order changes the cache behaviour of
// the tree walks (surface_residuals queries in input order).
geom::PointCloud in_strips(const geom::PointCloud& model) {
  std::vector<std::size_t> order(model.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) { return std::make_pair(std::floor(model.points[i].x() / 5), model.points[i].y()); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  geom::PointCloud sorted = model;
  for (std::size_t i = 0; i < order.size(); ++i) sorted.points[i] = model.points[order[i]], sorted.normals[i] = model.normals[order[i]];
  return sorted;
}

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

struct Run {
  double build_ms, residuals_ms, total_ms, rmse_mm, coverage;
};

// One cold run: a fresh surface (its planes are computed lazily, inside the residual pass).
Run run(const geom::PointCloud& surface_cloud, const geom::PointCloud& queries, unsigned threads) {
  const auto t0 = Clock::now();
  auto surface = registration::ScanSurface::from_cloud(surface_cloud);
  const auto t1 = Clock::now();
  auto r = registration::surface_residuals(queries.points, Eigen::Isometry3d::Identity(), *surface, {10.0, threads});
  const auto t2 = Clock::now();
  if (!surface || !r) std::abort();
  return {ms(t0, t1), ms(t1, t2), ms(t0, t2), r->stats.rmse_mm, r->coverage};
}

void report(const char* name, const geom::PointCloud& surface_cloud, const geom::PointCloud& queries, int repeats) {
  std::printf("%s: surface over %zu points, %zu queries\n", name, surface_cloud.points.size(), queries.points.size());
  std::printf("  threads  build (ms)  residuals (ms)  total (ms)  RMSE (mm)  coverage   [median of %d]\n", repeats);
  for (unsigned threads : {1u, 2u}) {
    std::vector<Run> runs;
    for (int i = 0; i < repeats; ++i) runs.push_back(run(surface_cloud, queries, threads));
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.total_ms < b.total_ms; });
    const Run& m = runs[runs.size() / 2];
    std::printf("  %7u  %10.1f  %14.1f  %10.1f  %9.4f  %8.4f\n", threads, m.build_ms, m.residuals_ms, m.total_ms, m.rmse_mm,
                m.coverage);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  seampath::memory::keep_freed_memory(std::size_t{1024} << 20);
  std::mt19937_64 rng(5);
  const geom::PointCloud scan = organised_scan(1000, rng);  // 1,000,000 points, 0.5 mm grid
  const geom::PointCloud model = model_sample(500'000, rng);
  report("the method's direction (model points, random order, vs the scanned surface)", scan, model, repeats);
  report("same, model points in 5 mm strips (a sample written surface patch by patch)", scan, in_strips(model), repeats);
  report("reverse (scan points vs a surface over the model)", model, scan, repeats);
  // A dense scan (≥ 250k points) is measured through its surfels (~16 points each, noise averaged),
  // so exact model points read well below the scan's σ; the reverse measures noisy scan points
  // against exact model surfels, so it reads σ itself.
  std::printf("expected RMSE: < 0.05 mm against the scan's surfels (its noise averaged), ≈ 0.05 mm (σ) in reverse; "
              "issue goal: total ≤ 300 ms on 2 threads\n");
  return 0;
}
