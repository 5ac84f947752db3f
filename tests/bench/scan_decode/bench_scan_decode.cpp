// bench_scan_decode: decode time split (median of 20, one core), centre accuracy against the
// simulator's ground truth, and point error at several noise levels (issue 4).
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <new>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string_view>
#include <vector>

#include "seampath/scan/simulator.hpp"
#include "seampath/scan/stripe_decoder.hpp"

using namespace seampath::scan;
using seampath::geom::Vec3;

// Heap accounting for the peak memory of a decode: every operator new/delete of the process goes
// through these (the decoder allocates only through std containers).
namespace {
std::atomic<std::size_t> g_live{0}, g_peak{0};
void note_alloc(void* p) {
  const std::size_t now = g_live += malloc_usable_size(p);
  for (std::size_t peak = g_peak; now > peak && !g_peak.compare_exchange_weak(peak, now);) {
  }
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  note_alloc(p);
  return p;
}
void operator delete(void* p) noexcept {
  if (p) g_live -= malloc_usable_size(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {

Calibration calib() { return example_calibration(); }

SimulatedScan scene(const Calibration& c, double noise, std::uint64_t seed) {
  SimulationOptions o;
  o.noise_sigma = noise, o.seed = seed;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.15, Vec3::UnitY()) * Eigen::AngleAxisd(0.1, Vec3::UnitZ()));
  o.T_S_mesh = T;  // a gently tilted plane through (0, 0, 0): depth varies over the image
  return simulate(plane_mesh(0, -600, 600, -600, 600), c, o);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Ground-truth centre row of stripe n in a column: where the light-plane coordinate of the true
// surface, linear between pixel centres, equals n.
double true_centre(const SimulatedScan& s, const Calibration& c, double row, int col, int n) {
  const int r0 = int(std::floor(row));
  const Vec3 &a = s.point_S[s.index(r0, col)], &b = s.point_S[s.index(r0 + 1, col)];
  if (!std::isfinite(a.x()) || !std::isfinite(b.x())) return NAN;
  const double n0 = project(c, a).n, n1 = project(c, b).n;
  return r0 + (n0 - n) / (n0 - n1);
}

}  // namespace

int main(int argc, char** argv) {
  const Calibration c = calib();
  // --repeat N: only decode the noise-2 image N times (for a profiler), print nothing else.
  if (argc == 3 && std::string_view(argv[1]) == "--repeat") {
    const SimulatedScan s = scene(c, 2.0, 42);
    const GreyImage img = GreyImage::from_u8(s.width, s.height, s.image);
    // Thread CPU time as well as wall time: the former is steadier on a shared machine.
    auto cpu_ms = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
    };
    std::vector<double> ms, cpu;
    for (int i = 0, n = std::max(1, std::atoi(argv[2])); i < n; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_ms();
      const bool ok = decode(img, c).has_value();
      cpu.push_back(cpu_ms() - c0);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (!ok && !std::getenv("SEAMPATH_BENCH_IGNORE_ERRORS")) return 1;
    }
    std::printf("decode: median %.3f ms wall, %.3f ms thread CPU, of %zu\n", median(ms), median(cpu), ms.size());
    return 0;
  }
  for (double noise : {0.0, 2.0, 5.0, 10.0}) {
    const SimulatedScan s = scene(c, noise, 42);
    const GreyImage img = GreyImage::from_u8(s.width, s.height, s.image);
    auto first = decode(img, c);
    if (!first) {
      std::printf("noise %.0f: decode failed: %s\n", noise, first.error().message.c_str());
      continue;
    }
    std::vector<double> errs;
    double sq = 0;
    int nc = 0;
    for (const auto& p : first->points) {
      const double d_true = true_depth_at(s, p.row, p.col);
      if (!std::isfinite(d_true)) continue;
      const Vec3 dir(-1, (p.col - c.h0) * c.P, -(p.row - c.v0) * c.P);
      errs.push_back(std::abs((c.Dp - p.p_S.x()) - d_true) * dir.norm());
      const double r_true = true_centre(s, c, p.row, p.col, p.stripe);
      if (std::isfinite(r_true)) sq += (p.row - r_true) * (p.row - r_true), ++nc;
    }
    std::sort(errs.begin(), errs.end());
    double mean = 0;
    for (double e : errs) mean += e;
    mean /= double(std::max<std::size_t>(1, errs.size()));
    std::printf("noise %4.1f: %zu points, %d stripes, %d segments rejected, %d empty columns; centre RMS %.4f px; "
                "point error mean %.4f mm, p99 %.4f mm\n",
                noise, first->points.size(), first->stripes_found, first->segments_rejected, first->empty_columns,
                std::sqrt(sq / std::max(1, nc)), mean, errs.empty() ? NAN : errs[errs.size() * 99 / 100]);
    if (noise != 2.0) continue;
    Eigen::Isometry3d T_base_S = Eigen::Isometry3d::Identity();
    T_base_S.translate(Vec3(800, -200, 600)).rotate(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
    std::vector<double> tc, ti, tt, tb, total;
    for (int i = 0; i < 20; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      auto d = decode(img, c);
      const auto t1 = std::chrono::steady_clock::now();
      const auto base = to_base(*d, T_base_S);
      const auto t2 = std::chrono::steady_clock::now();
      tc.push_back(d->ms_centres), ti.push_back(d->ms_indexing), tt.push_back(d->ms_triangulation);
      tb.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      total.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
      if (base.size() != d->points.size()) return 1;
    }
    const std::size_t live_before = g_live;
    g_peak = live_before;
    const auto probe = decode(img, c);
    const std::size_t peak_bytes = g_peak - live_before;
    std::printf("decode at noise 2: peak heap %.2f MiB above its input (the 16-bit image, %.2f MiB), result %zu points\n",
                double(peak_bytes) / (1 << 20), double(img.data.size() * 2) / (1 << 20), probe->points.size());
    std::printf("decode at noise 2 (median of 20, one core): centres %.3f ms, indexing %.3f ms, triangulation %.3f ms, "
                "to base %.3f ms, total %.3f ms (fastest of 20: %.3f ms)\n",
                median(tc), median(ti), median(tt), median(tb), median(total),
                *std::min_element(total.begin(), total.end()));
  }
  return 0;
}
