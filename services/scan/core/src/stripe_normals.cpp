#include "seampath/scan/stripe_decoder.hpp"

#include <cmath>
#include <cstdint>

namespace seampath::scan {
namespace {
constexpr double kKinkCos = 0.94;  // ~20°
constexpr int kBorrowColumns = 12;     // how far along its stripe a point looks for a trusted normal
constexpr double kBorrowMm = 6;        // … and no farther in space
constexpr double kInPlaneSin = 0.17;   // that normal within ~10° of perpendicular to its stripe
}  // namespace

std::vector<geom::Vec3> grid_normals(const DecodedScan& scan, const Calibration& calib) {
  const geom::Vec3 camera(calib.Dp, 0, calib.Ds);
  const int stripes = scan.grid_stripes, width = scan.grid_width;
  auto index_at = [&](int s, int c) -> std::int32_t {  // −1: no point (or a cell two centres claim)
    if (s < 0 || s >= stripes || c < 0 || c >= width) return -1;
    return scan.grid[static_cast<std::size_t>(s) * width + c];
  };
  auto at = [&](int s, int c) -> const geom::Vec3* {
    const std::int32_t i = index_at(s, c);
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
  std::vector<geom::Vec3> normals(scan.points.size()), along_dir(scan.points.size(), geom::Vec3::Zero());
  std::vector<std::uint8_t> trusted(scan.points.size(), 0);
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
    trusted[i] = n.norm() > 1e-12;
    if (along && along->norm() > 1e-12) along_dir[i] = along->normalized();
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
  // A point without a trusted neighbour across takes the normal of the nearest trusted point of
  // its own stripe a few mm away on the same face: one whose normal is perpendicular to this
  // point's stripe direction (the stripe lies in that surface).
  std::vector<geom::Vec3> borrowed = normals;
  for (const auto& p : scan.points) {
    const std::size_t i = static_cast<std::size_t>(&p - scan.points.data());
    if (trusted[i] || along_dir[i].isZero()) continue;
    const int s = p.stripe - calib.n_min;
    for (int k = 1; k <= kBorrowColumns; ++k) {
      bool done = false;
      for (const int c : {p.col - k, p.col + k}) {
        const std::int32_t j = index_at(s, c);
        if (j < 0 || !trusted[static_cast<std::size_t>(j)]) continue;
        const geom::Vec3& q = scan.points[static_cast<std::size_t>(j)].p_S;
        const geom::Vec3& m = normals[static_cast<std::size_t>(j)];
        if ((q - p.p_S).norm() > kBorrowMm || std::abs(m.dot(along_dir[i])) > kInPlaneSin) continue;
        borrowed[i] = m;
        done = true;
        break;
      }
      if (done) break;
    }
  }
  return borrowed;
}

}  // namespace seampath::scan
