#include "bench_scenes.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/raycast/ray_scene.hpp"
#include "seampath/cad/visible_surface.hpp"
#include "seampath/cloud/cloud_io.hpp"
#include "seampath/cloud/normals.hpp"

namespace seampath::bench {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A camera at `eye` looking at `at`, OpenCV axes (z forward, x right, y down), world z up.
geom::Pose look_at(const geom::Vec3& eye, const geom::Vec3& at) {
  const geom::Vec3 z = (at - eye).normalized();
  const geom::Vec3 x = z.cross(geom::Vec3::UnitZ()).normalized();
  const geom::Vec3 y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x, R.col(1) = y, R.col(2) = z;
  return {eye, Eigen::Quaterniond(R)};
}

geom::Vec3 centroid(const geom::PointCloud& c) {
  geom::Vec3 s = geom::Vec3::Zero();
  for (const auto& p : c.points) s += p;
  return s / double(std::max<std::size_t>(1, c.points.size()));
}

}  // namespace

IcpScene tee_on_table(const std::string& data_dir, std::size_t cad_points, int width, int height) {
  mesh::LoadOptions load;
  load.units = geom::Units::m;
  auto loaded = mesh::load_mesh(read_file(data_dir + "/weld_tee/8in10in_tee_01.ply"), load);
  if (!loaded) throw std::runtime_error("tee: " + loaded.error().message);
  const geom::TriangleMesh& tee = loaded->mesh;
  const geom::Aabb box = tee.bbox();
  const geom::Vec3 centre = 0.5 * (box.min + box.max);

  IcpScene s;
  s.name = "tee on table, " + std::to_string(cad_points / 1000) + "k CAD sample vs " +
           std::to_string(std::size_t(width) * std::size_t(height) / 1000) + "k organised scan";
  s.T_true = Eigen::Translation3d(centre) * Eigen::AngleAxisd(3.0 * M_PI / 180, geom::Vec3(1, 2, 3).normalized()) *
             Eigen::Translation3d(-centre);
  s.T_true.pretranslate(geom::Vec3(8, -5, 3));  // 3° about the part's centre and 10 mm off
  s.max_correspondence_mm = 20;

  // The scanner 600 mm from the part, above and to one side, so that it sees the top and two sides.
  const double extent = (box.max - box.min).norm();
  cad::PerspectiveView view;
  view.pose = look_at(centre + geom::Vec3(-0.45, -0.55, 0.70).normalized() * 600, centre);
  view.width = width, view.height = height;
  view.fx = view.fy = 0.5 * width * 600 / (0.75 * extent);  // the part fills about 2/3 of the image
  view.cx = 0.5 * (width - 1), view.cy = 0.5 * (height - 1);

  // CAD: the visible surface at the nominal pose.
  raycast::RayScene cad_scene(tee);
  cad::VisibilityOptions vis;
  vis.view = view;
  vis.max_points = cad_points;
  auto visible = cad::sample_visible_surface(cad_scene, tee, vis);
  if (!visible) throw std::runtime_error("visible surface: " + visible.error().message);
  s.cad_sample = std::move(visible->samples);

  // Scan: the displaced tee on a table plane 1 mm below it, one ray per pixel.
  geom::TriangleMesh scene = geom::transformed(tee, s.T_true);
  const double zt = box.min.z() - 1, r = 2000;
  const int b = int(scene.vertices.size());
  for (const geom::Vec3& v : {geom::Vec3(-r, -r, zt), geom::Vec3(r, -r, zt), geom::Vec3(r, r, zt), geom::Vec3(-r, r, zt)}) {
    scene.vertices.push_back(centre.cwiseProduct(geom::Vec3(1, 1, 0)) + v);
  }
  scene.triangles.emplace_back(b, b + 1, b + 2);
  scene.triangles.emplace_back(b, b + 2, b + 3);
  geom::update_face_normals(scene);
  raycast::RayScene scan_scene(scene);
  const Eigen::Isometry3d T_cam = view.pose.to_isometry();
  std::vector<raycast::Ray> rays;
  rays.reserve(std::size_t(width) * std::size_t(height));
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const geom::Vec3 d_cam((col - view.cx) / view.fx, (row - view.cy) / view.fy, 1.0);
      rays.push_back({T_cam.translation(), (T_cam.linear() * d_cam).normalized()});
    }
  }
  const auto hits = scan_scene.intersect(rays, 0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.05);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit) continue;
    geom::Vec3 n = hits[i].normal;
    if (n.dot(rays[i].direction) > 0) n = -n;  // facing the scanner
    s.scan.points.push_back(rays[i].origin + (hits[i].t + noise(rng)) * rays[i].direction);
    s.scan.normals.push_back(n);
  }
  return s;
}

IcpScene bunny_pair(const std::string& data_dir) {
  auto read = [&](const std::string& file) {
    auto r = cloud::read_cloud(read_file(data_dir + "/bunny/" + file), cloud::CloudFormat::ply, 1000.0);
    if (!r) throw std::runtime_error(file + ": " + r.error().message);
    cloud::NormalOptions no;
    no.viewpoint = geom::Vec3(0, 0, 1000);  // the scanner looked along −z of each scan's frame
    cloud::estimate_normals(r->cloud, no);
    return std::move(r->cloud);
  };
  IcpScene s;
  s.name = "bunny bun045 onto bun000 (real range scans)";
  s.cad_sample = read("bun045.ply");
  s.scan = read("bun000.ply");
  // bun.conf: p_common = R(q)ᵀ·p_scan + t (data README), bun000 is the common frame.
  std::istringstream conf(read_file(data_dir + "/bunny/bun.conf"));
  for (std::string line; std::getline(conf, line);) {
    std::istringstream ls(line);
    std::string kind, file;
    double tx, ty, tz, qx, qy, qz, qw;
    if (ls >> kind >> file >> tx >> ty >> tz >> qx >> qy >> qz >> qw && kind == "bmesh" && file == "bun045.ply") {
      s.T_true.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix().transpose();
      s.T_true.translation() = 1000.0 * geom::Vec3(tx, ty, tz);
    }
  }
  const geom::Vec3 c = centroid(s.cad_sample);
  Eigen::Isometry3d perturb = Eigen::Translation3d(s.T_true * c) *
                              Eigen::AngleAxisd(5.0 * M_PI / 180, geom::Vec3(0.3, 1, 0.2).normalized()) *
                              Eigen::Translation3d(-(s.T_true * c));
  perturb.pretranslate(geom::Vec3(3, -4, 0));  // 5 mm
  s.initial = perturb * s.T_true;
  s.max_correspondence_mm = 5;
  return s;
}

PoseError pose_error(const IcpScene& scene, const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd d(T.linear().transpose() * scene.T_true.linear());
  const geom::Vec3 c = centroid(scene.cad_sample);
  return {std::abs(d.angle()) * 180 / M_PI, (T * c - scene.T_true * c).norm()};
}

}  // namespace seampath::bench
