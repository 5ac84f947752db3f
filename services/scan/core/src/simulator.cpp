#include "seampath/scan/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "seampath/raycast/ray_scene.hpp"

namespace seampath::scan {

SimulatedScan simulate(const geom::TriangleMesh& mesh_in, const Calibration& c, const SimulationOptions& opt) {
  if (auto err = validate(c)) throw std::invalid_argument("calibration " + err->pointer + ": " + err->message);
  const geom::TriangleMesh mesh = opt.T_S_mesh ? geom::transformed(mesh_in, *opt.T_S_mesh) : mesh_in;

  SimulatedScan out;
  out.width = c.width, out.height = c.height;
  const std::size_t npx = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.depth.assign(npx, nan);
  out.point_S.assign(npx, geom::Vec3::Constant(nan));
  out.lit.assign(npx, 0);
  std::vector<float> light(npx, 0.0f);

  if (!mesh.triangles.empty()) {
    // Camera ray of pixel (v, h): the points imaged there are x = Dp − d, y = h·P·d, z = Ds − v·P·d
    // (invert v = (Ds − z)/(P·d), h = y/(P·d)), so with direction (−1, h·P, −v·P) the ray
    // parameter t is the depth d itself.
    std::vector<raycast::Ray> rays(npx);
    const geom::Vec3 cam(c.Dp, 0, c.Ds);
    for (int r = 0; r < c.height; ++r) {
      for (int col = 0; col < c.width; ++col) {
        const double v = r - c.v0, h = col - c.h0;
        rays[out.index(r, col)] = {cam, geom::Vec3(-1, h * c.P, -v * c.P)};
      }
    }
    const raycast::RayScene scene(mesh);
    const std::vector<raycast::RayHit> hits = scene.intersect(rays, opt.threads);
    const geom::Vec3 projector(c.Dp, 0, 0);
    const double spacing_px = c.W / (c.P * c.Dp);         // stripe pitch on the image, rows
    const double sigma_w = opt.stripe_width_px / 2.354820045;  // FWHM → σ
    for (std::size_t i = 0; i < npx; ++i) {
      if (!hits[i].hit || hits[i].t <= 0) continue;
      const geom::Vec3 p = rays[i].origin + hits[i].t * rays[i].direction;
      out.point_S[i] = p;
      out.depth[i] = hits[i].t;
      // Shadow ray towards the projector centre; the small margin keeps the hit's own triangle out.
      const raycast::Ray shadow{p, projector - p};
      if (scene.occluded(shadow, 1e-4, 1.0 - 1e-6)) continue;
      out.lit[i] = 1;
      const double n = project(c, p).n;
      // Nearest projected stripe: only integer planes in [n_min, n_max] exist.
      const double n_near = std::clamp(std::round(n), double(c.n_min), double(c.n_max));
      const double off_rows = (n - n_near) * spacing_px;
      light[i] = static_cast<float>(opt.amplitude * std::exp(-off_rows * off_rows / (2 * sigma_w * sigma_w)));
    }
  }

  cv::Mat L(c.height, c.width, CV_32F, light.data());
  if (opt.blur_sigma_px > 0) cv::GaussianBlur(L, L, cv::Size(0, 0), opt.blur_sigma_px, opt.blur_sigma_px, cv::BORDER_REPLICATE);

  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> noise(0.0, opt.noise_sigma > 0 ? opt.noise_sigma : 1.0);
  out.image.resize(npx);
  for (std::size_t i = 0; i < npx; ++i) {
    double g = opt.ambient + light[i];
    if (opt.noise_sigma > 0) g += noise(rng);
    out.image[i] = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));  // sensor saturates
  }
  return out;
}

}  // namespace seampath::scan
