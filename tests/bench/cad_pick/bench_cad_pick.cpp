// bench_cad_pick [rays=100000] [grid=708]: rays/s of seampath::cad::pick against raw Embree on
// an Embree scene built as RayScene builds its own (the limit) and against Open3D's RaycastingScene, on a ~1M-triangle noisy
// height field. Each figure is the median of 5 timed runs after one warm-up run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "raw_embree.hpp"
#include "seampath/cad/picking.hpp"
#include "seampath/raycast/ray_scene.hpp"
#ifdef SEAMPATH_BENCH_OPEN3D
#include "open3d_peer.hpp"
#endif

namespace {

using seampath::raycast::Ray;
using seampath::geom::TriangleMesh;
using seampath::geom::Vec3;
using Clock = std::chrono::steady_clock;

constexpr int kRepeats = 5;

// n × n vertices over 1000 × 1000 mm: smooth waves plus ±2 mm noise, so that the BVH is not
// trivially flat. Deterministic (fixed seed).
TriangleMesh height_field(int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> noise(-2, 2);
  const double step = 1000.0 / (n - 1);
  TriangleMesh m;
  m.vertices.reserve(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i * step, y = j * step;
      m.vertices.emplace_back(x, y, 40 * std::sin(x / 97) * std::cos(y / 131) + 15 * std::sin(x / 23 + y / 37) + noise(rng));
    }
  m.triangles.reserve(2 * std::size_t(n - 1) * (n - 1));
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  seampath::geom::update_face_normals(m);  // as a cleaned, loaded mesh has them
  return m;
}

// Random origins above and around the part, each aimed at a random point of its footprint.
std::vector<Ray> aimed_rays(std::size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ox(-300, 1300), oz(300, 800), target(0, 1000);
  std::vector<Ray> rays(count);
  for (auto& r : rays) {
    r.origin = Vec3(ox(rng), ox(rng), oz(rng));
    r.direction = (Vec3(target(rng), target(rng), 0) - r.origin).normalized();
  }
  return rays;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::size_t count_differences(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// One contender: `run` casts all rays with the given thread count (timed); `ids` then reads the
// triangle id per ray from what it kept (not timed: a conversion for the comparison only).
struct Case {
  std::string name;
  std::function<void(unsigned)> run;
  std::function<std::vector<std::uint32_t>()> ids;
  double rate[2] = {0, 0};  // rays/s with 1 and 2 threads
  std::vector<std::uint32_t> result{};
};

// Each case: one warm-up run, then kRepeats timed runs back to back, so that every case is
// timed with its own scene warm in the caches (round-robin runs penalise whichever case follows
// a different scene: ~10% here). Median of the timed runs.
void measure(std::vector<Case>& cases, double ray_count) {
  const unsigned threads[2] = {1, 2};
  for (int k = 0; k < 2; ++k)
    for (Case& c : cases) {
      std::vector<double> s;
      for (int r = -1; r < kRepeats; ++r) {
        const auto t0 = Clock::now();
        c.run(threads[k]);
        if (r >= 0) s.push_back(seconds_since(t0));
      }
      c.result = c.ids();
      std::sort(s.begin(), s.end());
      c.rate[k] = ray_count / s[kRepeats / 2];
    }
}

std::vector<std::uint32_t> ids_of(const auto& hits) {  // Pick or RayHit → triangle id or kMiss
  std::vector<std::uint32_t> ids(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i) ids[i] = hits[i].hit ? hits[i].triangle : bench::kMiss;
  return ids;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t ray_count = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100000;
  const int grid = argc > 2 ? std::atoi(argv[2]) : 708;
  std::printf("load average at start: %s\n", loadavg().c_str());

  const TriangleMesh mesh = height_field(grid);
  const std::vector<Ray> rays = aimed_rays(ray_count);
  const std::vector<RTCRay> rtc_rays = bench::to_rtc_rays(rays);
  std::vector<float> rays6;  // Open3D's layout: [ox oy oz dx dy dz] per ray
  for (const Ray& r : rays)
    for (const Vec3* v : {&r.origin, &r.direction})
      for (int k = 0; k < 3; ++k) rays6.push_back(static_cast<float>((*v)[k]));
  std::printf("mesh: %zu triangles, %zu vertices; %zu rays\n", mesh.triangles.size(), mesh.vertices.size(), rays.size());

  auto timed = [](auto&& build, double& seconds) {
    const auto t0 = Clock::now();
    auto result = build();
    seconds = seconds_since(t0);
    return result;
  };
  double build_s = 0, plain_s = 0, o3d_like_s = 0, o3d_first_s = 0;
  const auto scene = timed([&] { return std::make_unique<seampath::raycast::RayScene>(mesh); }, build_s);
  // RayScene keeps its Embree scene to itself: the raw baselines get one built the same way.
  const RTCScene robust = bench::build_scene(mesh, RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_HIGH);
  const RTCScene plain = timed([&] { return bench::build_scene(mesh, RTC_SCENE_FLAG_NONE, RTC_BUILD_QUALITY_HIGH); }, plain_s);
  // Open3D 0.16's scene settings: ROBUST | CONTEXT_FILTER_FUNCTION, default (medium) build quality.
  const RTCScene o3d_like = timed([&] {
    return bench::build_scene(mesh, RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION),
                              RTC_BUILD_QUALITY_MEDIUM);
  }, o3d_like_s);

  std::vector<Case> cases;
  std::vector<seampath::cad::Pick> picks;
  std::vector<seampath::raycast::RayHit> hits;
  std::vector<std::uint32_t> raw1, raw16, plain1, recipe, o3d;
  auto add = [&cases](std::string name, std::function<void(unsigned)> run, std::function<std::vector<std::uint32_t>()> ids) {
    cases.push_back(Case{std::move(name), std::move(run), std::move(ids)});
  };
  auto keep = [](const std::vector<std::uint32_t>& v) { return [&v] { return v; }; };
  add("(a) seampath pick (p1, p2 refined)", [&](unsigned t) { picks = seampath::cad::pick(*scene, mesh, rays, t); },
      [&] { return ids_of(picks); });
  add("    RayScene::intersect batch (no p1)", [&](unsigned t) { hits = scene->intersect(rays, t); },
      [&] { return ids_of(hits); });
  add("(b) raw rtcIntersect1, RayScene's scene settings", [&](unsigned t) { raw1 = bench::raw_intersect1(robust, rtc_rays, t); }, keep(raw1));
  add("    raw rtcIntersect16 packets", [&](unsigned t) { raw16 = bench::raw_intersect16(robust, rtc_rays, t); }, keep(raw16));
  add("    raw rtcIntersect1, no ROBUST flag", [&](unsigned t) { plain1 = bench::raw_intersect1(plain, rtc_rays, t); },
      keep(plain1));
  add("(c') Open3D 0.16 recipe, mask fixed", [&](unsigned t) { recipe = bench::open3d_recipe(o3d_like, rays6, t); },
      keep(recipe));
#ifdef SEAMPATH_BENCH_OPEN3D
  bench::Open3dPeer peer(mesh, rays6);
  timed([&] { return peer.cast(1); }, o3d_first_s);  // the first call commits: Open3D builds lazily
  add("(c) Open3D 0.16 CastRays (never hits)", [&](unsigned t) { o3d = peer.cast(static_cast<int>(t)); }, keep(o3d));
#endif
  measure(cases, static_cast<double>(rays.size()));

  std::printf("scene build: RayScene (HIGH, ROBUST) %.2f s; without ROBUST %.2f s; Open3D settings %.2f s", build_s,
              plain_s, o3d_like_s);
  if (o3d_first_s > 0) std::printf("; Open3D first CastRays (commit + 1 cast) %.2f s", o3d_first_s);
  std::printf("\n\n%-40s %14s %14s\n", "rays/s (median of 5)", "1 thread", "2 threads");
  for (const Case& c : cases) std::printf("%-40s %14.0f %14.0f\n", c.name.c_str(), c.rate[0], c.rate[1]);
  auto find = [&cases](const char* tag) -> const Case& {
    return *std::find_if(cases.begin(), cases.end(), [&](const Case& c) { return c.name.rfind(tag, 0) == 0; });
  };
  const Case& a = find("(a)");
  for (const char* peer_tag : {"(b)", "(c')", "(c)"}) {
    if (std::none_of(cases.begin(), cases.end(), [&](const Case& c) { return c.name.rfind(peer_tag, 0) == 0; })) continue;
    const Case& p = find(peer_tag);
    std::printf("(a)/%-36s %14.2f %14.2f   goal >= %s\n", peer_tag, a.rate[0] / p.rate[0], a.rate[1] / p.rate[1],
                peer_tag[1] == 'b' ? "0.80" : "2.50");
  }

  std::printf("notes: threads = the count passed to each (Open3D: CastRays(rays, nthreads), a tbb::task_arena of\n"
              "that size). (c) never hits: Open3D 0.16 casts with ray.mask = 0 and Debian's Embree has ray masks\n"
              "on, so its time is a hitless traversal. (c') re-enacts Open3D's CastRays with the mask fixed.\n");
  const auto misses = static_cast<std::size_t>(std::count(a.result.begin(), a.result.end(), bench::kMiss));
  std::printf("\nhits of (a): %zu of %zu rays\n", a.result.size() - misses, rays.size());
  for (const Case& c : cases)
    if (&c != &a) std::printf("%-40s vs (a): %6zu rays differ in hit or triangle\n", c.name.c_str(), count_differences(c.result, a.result));
  std::printf("load average at end: %s\n", loadavg().c_str());
  rtcReleaseScene(robust);
  rtcReleaseScene(plain);
  rtcReleaseScene(o3d_like);
  return count_differences(a.result, find("(b)").result) == 0 ? EXIT_SUCCESS : EXIT_FAILURE;  // (a) and (b) must agree
}
