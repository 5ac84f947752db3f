// Ground-truth helpers and small test scenes for the simulator.
#include <cmath>
#include <limits>

#include "seampath/scan/simulator.hpp"

namespace seampath::scan {

double true_depth_at(const SimulatedScan& sim, double row, int col, double max_step_mm) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int r0 = static_cast<int>(std::floor(row));
  if (col < 0 || col >= sim.width || r0 < 0 || r0 + 1 >= sim.height) return nan;
  const double d0 = sim.depth[sim.index(r0, col)], d1 = sim.depth[sim.index(r0 + 1, col)];
  if (!std::isfinite(d0) || !std::isfinite(d1) || std::abs(d0 - d1) > max_step_mm) return nan;
  const double t = row - r0;
  return 1.0 / ((1 - t) / d0 + t / d1);
}

geom::TriangleMesh plane_mesh(double x0, double y0, double y1, double z0, double z1) {
  geom::TriangleMesh m;
  m.vertices = {{x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};  // normal +x
  geom::update_face_normals(m);
  return m;
}

Calibration example_calibration() {
  Calibration c;
  c.Ds = 150, c.Dp = 400, c.W = 4, c.P = 1.0 / 1400;
  c.v0 = 511.5, c.h0 = 639.5, c.width = 1280, c.height = 1024;
  c.n_min = 10, c.n_max = 70;
  c.depth_range_mm = {300, 500};
  return c;
}

}  // namespace seampath::scan
