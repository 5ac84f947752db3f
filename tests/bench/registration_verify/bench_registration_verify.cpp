// POST /v1/verify end to end (issue 5: "Time of the whole /v1/verify call for 100k vs 1M points:
// goal under 300 ms"): the real seampath-registration binary on loopback with a local artifact
// directory; a 20,000-point CAD sample (cad's default visible sample size) of a welded part
// (base, two walls, a shelf) against its scan moved by 1° and 2 mm (σ = 0.05 mm), 10 control
// points, ICP from identity. Cold: --surface-cache 0, so every call reads the scan and builds its
// surface; cached: the surface kept from a first call, as when several jobs verify one scan.
// Median of N client-side wall times, and the server's timing_ms split (medians).
//   bench_registration_verify [repeats = 7]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/geometry_json/json_codec.hpp"
#include "seampath/cloud/ply_writer.hpp"
#include "seampath/http/client.hpp"
#include "service_process.hpp"

namespace {

using namespace seampath;

struct Plate {
  geom::Vec3 origin, a, b;
};
// Base 400 × 300, walls x = 0 and y = 0 80 mm high, a shelf 40 mm above the base: 179,200 mm².
const std::vector<Plate> kPlates = {{{0, 0, 0}, {400, 0, 0}, {0, 300, 0}},
                                    {{0, 0, 0}, {0, 300, 0}, {0, 0, 80}},
                                    {{0, 0, 0}, {0, 0, 80}, {400, 0, 0}},
                                    {{300, 200, 40}, {80, 0, 0}, {0, 40, 0}}};
constexpr double kArea = 179'200;

// A grid scan of about n points (σ = 0.05 mm along the normals), or n uniform samples (exact).
geom::PointCloud sample(std::size_t n, bool grid, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> u(0, 1);
  geom::PointCloud c;
  for (const Plate& p : kPlates) {
    const geom::Vec3 normal = p.a.cross(p.b).normalized();
    const double area = p.a.cross(p.b).norm();
    if (grid) {
      const double step = std::sqrt(kArea / static_cast<double>(n));
      for (double s = step / 2; s < p.a.norm(); s += step)
        for (double t = step / 2; t < p.b.norm(); t += step) {
          c.points.push_back(p.origin + p.a.normalized() * s + p.b.normalized() * t + noise(rng) * normal);
          c.normals.push_back(normal);
        }
    } else {
      for (std::size_t k = 0; k < static_cast<std::size_t>(static_cast<double>(n) * area / kArea); ++k) {
        c.points.push_back(p.origin + p.a * u(rng) + p.b * u(rng));
        c.normals.push_back(normal);
      }
    }
  }
  return c;
}

Eigen::Isometry3d known_T() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 180, Eigen::Vector3d(0.36, 0.48, 0.8).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.2, -1.0, 1.2).normalized() * 2.0;
  return T;
}

// Ten weld points on the base, approached from 100 mm above (minimal control-point form).
nlohmann::json control_points() {
  nlohmann::json list = nlohmann::json::array();
  for (int k = 0; k < 10; ++k) {
    const geom::Vec3 p2(30 + 25 * k, 40 + 10 * k, 0);
    list.push_back({{"p2", geom::encode_point(p2)}, {"u", {0, 0, -1}}, {"approach", geom::encode_point(p2 + geom::Vec3(0, 0, 100))},
                    {"retreat", geom::encode_point(p2 + geom::Vec3(0, 0, 100))},
                    {"orientation", {0, std::sqrt(0.5), 0, std::sqrt(0.5)}}});  // x along −z
  }
  return list;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

int bench(const std::filesystem::path& dir, const std::string& body, std::size_t scan_points, bool cached, int repeats) {
  std::vector<std::string> args = {"--artifacts-dir", dir.string(), "--access-log", "false"};
  if (!cached) args.insert(args.end(), {"--surface-cache", "0"});
  contract::ServiceProcess service(contract::service_binary("registration"), args);
  http::Client client(*http::parse_url(service.url()));
  http::Headers headers;
  headers.set("content-type", "application/json");
  std::vector<double> wall;
  std::map<std::string, std::vector<double>> split;
  nlohmann::json last;
  for (int i = 0; i <= repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    auto r = client.request(http::Method::post, "/v1/verify", body, headers);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!r || r->status != 200) {
      std::fprintf(stderr, "verify failed: %s\n", r ? r->body.c_str() : r.error().c_str());
      return 1;
    }
    if (i == 0) continue;  // warm-up (fills the cache when it is on)
    last = nlohmann::json::parse(r->body);
    wall.push_back(ms);
    for (const auto& [k, v] : last["timing_ms"].items()) split[k].push_back(v.get<double>());
  }
  std::printf("%9zu  %-6s  %8.1f  %6.1f  %7.1f  %6.1f  %9.1f  %7.1f   %-7s %3d  %.4f\n", scan_points,
              cached ? "cached" : "cold", median(wall), median(split["read"]), median(split["surface"]),
              median(split["icp"]), median(split["rmse_and_control_points"]), median(split["total"]),
              last["verdict"].get<std::string>().c_str(), last["icp"]["iterations"].get<int>(),
              last["global_rmse_mm"].get<double>());
  service.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const auto dir = std::filesystem::temp_directory_path() / ("seampath-bench-verify-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  auto store = *artifacts::open_artifacts_dir(dir);
  std::mt19937_64 rng(7);
  const std::string cad = store->put(cloud::encode_ply(sample(20'000, false, rng)), "application/x-ply")->id.str();
  std::printf("POST /v1/verify, CAD sample %s, 10 control points; median of %d after one warm-up; times in ms\n",
              "20,000 points", repeats);
  std::printf("scan pts   surface   wall    read  surface     icp  rmse+cps  server   verdict it  global RMSE\n");
  for (const std::size_t n : {std::size_t{100'000}, std::size_t{1'000'000}}) {
    const geom::PointCloud scan = geom::transformed(sample(n, true, rng), known_T());
    const std::string id = store->put(cloud::encode_ply(scan), "application/x-ply")->id.str();
    const nlohmann::json body = {{"cad_sample", cad}, {"scan", {{"cloud", id}}}, {"control_points", control_points()}};
    for (const bool cached : {false, true})
      if (bench(dir, body.dump(), scan.points.size(), cached, repeats) != 0) return 1;
  }
  std::filesystem::remove_all(dir);
  return 0;
}
