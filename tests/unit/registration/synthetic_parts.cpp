#include "synthetic_parts.hpp"

#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/cad/visible_surface.hpp"

namespace seampath::registration::test {

using geom::Vec3;

void add_box(geom::TriangleMesh& mesh, const Vec3& lo, const Vec3& hi) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  // Corner k has bits (x, y, z); faces listed counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

geom::TriangleMesh plate_part(bool gusset) {
  geom::TriangleMesh m;
  add_box(m, Vec3(-100, -75, -10), Vec3(100, 75, 0));
  add_box(m, Vec3(-100, -5, 0), Vec3(100, 5, 80));
  if (gusset) add_box(m, Vec3(55, -75, 0), Vec3(65, -5, 60));
  geom::update_face_normals(m);
  return m;
}

geom::PointCloud visible_sample(const geom::TriangleMesh& mesh, const Vec3& direction, std::size_t n,
                                std::uint64_t seed) {
  const raycast::RayScene scene(mesh);
  cad::VisibilityOptions o;
  o.view = cad::OrthographicView{direction.normalized(), 256, 256};
  o.max_points = n;
  o.seed = seed;
  auto s = cad::sample_visible_surface(scene, mesh, o);
  if (!s) throw std::runtime_error("visible_sample: " + s.error().message);
  return s->samples;
}

geom::PointCloud whole_sample(const geom::TriangleMesh& mesh, std::size_t n, std::uint64_t seed) {
  std::vector<double> cdf;
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    total += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a)
                       .norm();
    cdf.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  geom::PointCloud out;
  const auto normals = geom::compute_face_normals(mesh);
  for (std::size_t k = 0; k < n; ++k) {
    const auto it = std::lower_bound(cdf.begin(), cdf.end(), U(rng) * total);
    const auto ti = static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - cdf.begin(), static_cast<std::ptrdiff_t>(cdf.size()) - 1));
    const auto& t = mesh.triangles[ti];
    const double r1 = std::sqrt(U(rng)), r2 = U(rng);
    out.points.push_back((1 - r1) * mesh.vertices[static_cast<std::size_t>(t[0])] +
                         r1 * (1 - r2) * mesh.vertices[static_cast<std::size_t>(t[1])] +
                         r1 * r2 * mesh.vertices[static_cast<std::size_t>(t[2])]);
    out.normals.push_back(normals[ti]);
  }
  return out;
}

geom::PointCloud make_scan(const geom::PointCloud& pts, const Eigen::Isometry3d& T, double sigma, std::uint64_t seed,
                           const std::function<bool(const Vec3&)>& keep) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0, sigma);
  geom::PointCloud out;
  for (const Vec3& p : pts.points) {
    if (keep && !keep(p)) continue;
    out.points.push_back(T * p + Vec3(N(rng), N(rng), N(rng)));
  }
  return out;
}

Eigen::Isometry3d make_pose(const Vec3& axis, double angle_deg, const Vec3& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_deg * std::numbers::pi / 180, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace seampath::registration::test
