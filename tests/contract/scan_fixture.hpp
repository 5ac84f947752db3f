#pragma once
// The scan service on an ephemeral port with a private artifact directory, plus helpers that put
// inputs into that directory and read outputs back, and a PLY body reader for the outputs.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "seampath/scan/simulator.hpp"
#include "compute_service_test.hpp"

namespace seampath::contract {

class ScanContract : public ComputeServiceTest {
 protected:
  ScanContract() : ComputeServiceTest("scan") {}
};

// scan::example_calibration() in JSON.
inline nlohmann::json calibration() {
  return {{"Ds", 150}, {"Dp", 400}, {"W", 4}, {"P", 1.0 / 1400}, {"v0", 511.5}, {"h0", 639.5},
          {"width", 1280}, {"height", 1024}, {"n_min", 10}, {"n_max", 70}, {"depth_range_mm", {300, 500}}};
}
inline const nlohmann::json kIdentity = {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}};

// The core simulator's image of the plane x = 0 in S (depth 400 mm, all 61 stripes of [10, 70] on
// the image) as PNG bytes.
inline std::string simulated_plane_png(double noise_sigma) {
  scan::SimulationOptions options;
  options.noise_sigma = noise_sigma;
  const auto sim = scan::simulate(scan::plane_mesh(0, -300, 300, -300, 300), scan::example_calibration(), options);
  const cv::Mat image(sim.height, sim.width, CV_8UC1, const_cast<std::uint8_t*>(sim.image.data()));
  std::vector<unsigned char> png;
  EXPECT_TRUE(cv::imencode(".png", image, png));
  return {png.begin(), png.end()};
}

// The vertices of a binary PLY whose vertex properties are all float32 (`floats` per vertex).
inline std::vector<std::vector<float>> ply_float_rows(const std::string& ply, std::size_t floats) {
  const std::size_t header = ply.find("end_header\n") + 11;
  std::vector<std::vector<float>> rows((ply.size() - header) / (floats * sizeof(float)), std::vector<float>(floats));
  for (std::size_t i = 0; i < rows.size(); ++i) std::memcpy(rows[i].data(), ply.data() + header + i * floats * sizeof(float), floats * sizeof(float));
  return rows;
}

// A vertex of the decode route's cloud: x y z nx ny nz (float32), stripe (int32), row (float32),
// col (int32), as its PLY header declares.
struct DecodedVertex {
  float p[3], n[3];
  std::int32_t stripe;
  float row;
  std::int32_t col;
};
static_assert(sizeof(DecodedVertex) == 36);
inline const char* kDecodedPlyProperties =
    "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
    "property float nz\nproperty int stripe\nproperty float row\nproperty int col\nend_header\n";

inline std::vector<DecodedVertex> decoded_vertices(const std::string& ply) {
  const std::size_t header = ply.find("end_header\n") + 11;
  std::vector<DecodedVertex> v((ply.size() - header) / sizeof(DecodedVertex));
  std::memcpy(v.data(), ply.data() + header, v.size() * sizeof(DecodedVertex));
  return v;
}

}  // namespace seampath::contract
