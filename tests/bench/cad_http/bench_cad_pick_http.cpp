// A 10,000-ray pick request over HTTP on loopback with the mesh cached (issue 3 goal: < 20 ms).
// Starts the real seampath-cad binary, loads the Stanford bunny (69,451 triangles), and times
// POST /v1/meshes/{id}/pick end to end (JSON encode in the client excluded: prepared once).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "seampath/http/client.hpp"
#include "service_process.hpp"

using namespace seampath;

int main(int argc, char** argv) {
  const int rays = argc > 1 ? std::atoi(argv[1]) : 10000;
  const std::string data = std::string(SEAMPATH_DATA_DIR) + "/bunny/bun_zipper.ply";
  std::ifstream in(data, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "missing %s\n", data.c_str());
    return 1;
  }
  std::stringstream bytes;
  bytes << in.rdbuf();
  const auto dir = std::filesystem::temp_directory_path() / "seampath-bench-cad-http";
  std::filesystem::remove_all(dir);
  contract::ServiceProcess cad(contract::service_binary("cad"), {"--artifacts-dir", dir.string(), "--access-log", "false"});
  http::Client client(*http::parse_url(cad.url()));

  http::Headers ply;
  ply.set("content-type", "application/x-ply");
  auto loaded = client.request(http::Method::post, "/v1/meshes?units=m", bytes.str(), ply);
  if (!loaded || loaded->status != 201) {
    std::fprintf(stderr, "load failed\n");
    return 1;
  }
  const auto summary = nlohmann::json::parse(loaded->body);
  const std::string id = summary["mesh_id"];
  const auto lo = summary["bbox"]["min"], hi = summary["bbox"]["max"];

  // Rays from above the box towards random points of its bottom face: most hit the bunny.
  std::mt19937_64 rng(42);
  auto in_range = [&](int k) { return std::uniform_real_distribution<double>(lo[k].get<double>(), hi[k].get<double>())(rng); };
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < rays; ++i) {
    const double x = in_range(0), y = in_range(1);
    list.push_back({{"origin", {x, y, hi[2].get<double>() + 100}}, {"direction", {0, 0, -1}}});
  }
  const std::string json_body = nlohmann::json{{"rays", list}}.dump();
  std::string binary_body;  // the same rays as little-endian float64 ox oy oz dx dy dz
  for (const auto& r : list) {
    for (const auto& key : {"origin", "direction"}) {
      for (int k = 0; k < 3; ++k) {
        const double v = r[key][k].get<double>();
        binary_body.append(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
  }
  for (const bool binary : {false, true}) {
  const std::string& body = binary ? binary_body : json_body;
  http::Headers headers;
  headers.set("content-type", binary ? "application/vnd.seampath.rays" : "application/json");
  std::vector<double> ms;
  std::size_t hits = 0;
  for (int i = 0; i < 25; ++i) {
    const auto start = std::chrono::steady_clock::now();
    auto r = client.request(http::Method::post, "/v1/meshes/" + id + "/pick", body, headers);
    const double elapsed = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!r || r->status != 200) {
      std::fprintf(stderr, "pick failed: %s\n", r ? r->body.c_str() : r.error().c_str());
      return 1;
    }
    if (i == 0) {
      const auto response = nlohmann::json::parse(r->body);
      for (const auto& h : response["hits"]) hits += h["hit"].get<bool>();
      continue;  // warm-up
    }
    ms.push_back(elapsed);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("POST /pick, %d rays as %s (%zu hits), request %zu bytes, bunny %s triangles\n", rays,
              binary ? "binary" : "JSON", hits, body.size(), summary["triangles"].dump().c_str());
  std::printf("  median %.2f ms   p90 %.2f ms   min %.2f ms   (24 requests after one warm-up)\n", ms[ms.size() / 2],
              ms[ms.size() * 9 / 10], ms.front());
  }
  cad.stop();
  std::filesystem::remove_all(dir);
  return 0;
}
