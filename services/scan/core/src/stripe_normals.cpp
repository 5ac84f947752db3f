#include "seampath/scan/stripe_decoder.hpp"

namespace seampath::scan {
namespace {
constexpr double kKinkCos = 0.94;  // ~20°
}  // namespace

std::vector<geom::Vec3> grid_normals(const DecodedScan& scan, const Calibration& calib) {
  const geom::Vec3 camera(calib.Dp, 0, calib.Ds);
  const int stripes = scan.grid_stripes, width = scan.grid_width;
  auto at = [&](int s, int c) -> const geom::Vec3* {
    if (s < 0 || s >= stripes || c < 0 || c >= width) return nullptr;
    const std::int32_t i = scan.grid[static_cast<std::size_t>(s) * width + c];
    return i < 0 ? nullptr : &scan.points[static_cast<std::size_t>(i)].p_S;
  };
  // The widest central difference up to `reach` steps (a longer baseline averages the depth
  // noise down), one-sided where a side is missing; nullopt when neither side exists.
  // (The point itself, not its grid cell: a cell two centres claim holds neither.)
  auto difference = [&](const geom::Vec3& self, int s, int c, int ds, int dc, int reach) -> std::optional<geom::Vec3> {
    const geom::Vec3* m = &self;
    for (int k = reach; k >= 1; --k) {
      const geom::Vec3 *a = at(s + k * ds, c + k * dc), *b = at(s - k * ds, c - k * dc);
      if (a && b) return *a - *b;
    }
    for (int k = reach; k >= 1; --k) {
      if (const geom::Vec3* a = at(s + k * ds, c + k * dc)) return *a - *m;
      if (const geom::Vec3* b = at(s - k * ds, c - k * dc)) return *m - *b;
    }
    return std::nullopt;
  };
  std::vector<geom::Vec3> normals(scan.points.size());
  for (const auto& p : scan.points) {
    const std::size_t i = static_cast<std::size_t>(&p - scan.points.data());
    const geom::Vec3 to_camera = (camera - p.p_S).normalized();
    const int s = p.stripe - calib.n_min;
    // Stripes are ~a dozen pixels apart: a few columns along match one stripe across.
    auto along = difference(p.p_S, s, p.col, 0, 1, 6), across = difference(p.p_S, s, p.col, 1, 0, 1);
    // Across a kink (the neighbouring stripes on another face: a seam, a block's edge, sparse
    // stripes) the difference mixes two surfaces: where the two sides bend by more than
    // kKinkCos, neither is trusted.
    const geom::Vec3 *up = at(s + 1, p.col), *down = at(s - 1, p.col);
    if (up && down && (*up - p.p_S).normalized().dot((p.p_S - *down).normalized()) < kKinkCos) across.reset();
    geom::Vec3 n = along && across ? along->cross(*across) : geom::Vec3::Zero();
    // Without a trusted neighbour across: the direction to the camera, made perpendicular to the
    // stripe (the surface holds the stripe; of the normals that allows, the one facing the camera
    // most is the likeliest, and exact where the surface's tilt lies along the stripe).
    if (!(n.norm() > 1e-12) && along && along->norm() > 1e-12) {
      const geom::Vec3 t = along->normalized();
      n = to_camera - to_camera.dot(t) * t;
    }
    if (!(n.norm() > 1e-12)) n = to_camera;
    n.normalize();
    normals[i] = n.dot(to_camera) < 0 ? -n : n;
  }
  return normals;
}

}  // namespace seampath::scan
