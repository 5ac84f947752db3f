// Real data (tests/data/README.md): PCL's bun0/bun4 pair, the Stanford bunny range scans
// bun000/bun045 and the bunny mesh registered to bun045 as CAD-to-scan, all against the
// published ground truth. Metres in the files, millimetres here.
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/cloud/cloud_io.hpp"
#include "seampath/cloud/normals.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;
const std::string kData = SEAMPATH_DATA_DIR;

geom::PointCloud read(const std::string& path, std::size_t stride = 1) {
  auto r = cloud::read_cloud(test::read_file(path), cloud::CloudFormat::detect, 1000);
  EXPECT_TRUE(r) << path << ": " << r.error().message;
  if (stride == 1) return r->cloud;
  geom::PointCloud out;
  for (std::size_t i = 0; i < r->cloud.points.size(); i += stride) {
    out.points.push_back(r->cloud.points[i]);
    if (r->cloud.has_normals()) out.normals.push_back(r->cloud.normals[i]);
  }
  return out;
}

// bun.conf: "bmesh FILE tx ty tz qx qy qz qw"; p_common = R(q)ᵀ·p_scan + t (data README).
Eigen::Isometry3d conf_pose(const std::string& file) {
  std::ifstream f(kData + "/bunny/bun.conf");
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream s(line);
    std::string kind, name;
    double tx, ty, tz, qx, qy, qz, qw;
    if (s >> kind >> name >> tx >> ty >> tz >> qx >> qy >> qz >> qw && kind == "bmesh" && name == file) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix().transpose();
      T.translation() = 1000 * Vec3(tx, ty, tz);
      return T;
    }
  }
  ADD_FAILURE() << file << " not in bun.conf";
  return Eigen::Isometry3d::Identity();
}

// The initial guess: truth moved by 5° and 5 mm (about and along arbitrary fixed directions).
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T) {
  return test::make_pose(Vec3(0.3, -0.8, 0.5), 5, Vec3(3, -4, 0)) * T;
}

void report(const char* what, const IcpResult& r, const Eigen::Isometry3d& truth) {
  const auto [deg, mm] = pose_difference(r.T_scan_cad, truth);
  std::printf("%s: error %.3f deg %.3f mm, %d iterations (%s), fitness %.3f, rmse %.3f mm, %.1f ms\n", what, deg, mm,
              r.iterations, to_string(r.stop), r.fitness, r.rmse_mm, r.timing.total_ms);
}

TEST(BunnyData, PclPairBun4OntoBun0) {
  const geom::PointCloud scan_cloud = read(kData + "/pcl_bunny/bun0.pcd");
  geom::PointCloud cad = read(kData + "/pcl_bunny/bun4.pcd");
  cloud::estimate_normals(cad, {.k_neighbours = 10});
  Eigen::Matrix4d M;
  M << 0.826350588, -0.010600376, 0.563056248, -52.021100, 0.004136681, 0.999910111, 0.012753743, -0.383981,
      -0.563140830, -0.008209879, 0.826320158, -10.922300, 0, 0, 0, 1;
  Eigen::Isometry3d truth(M);
  truth.linear() = Eigen::Quaterniond(truth.linear()).normalized().toRotationMatrix();
  const auto surface = ScanSurface::from_cloud(scan_cloud);
  ASSERT_TRUE(surface);
  IcpOptions o;
  o.max_correspondence_mm = 20;
  for (const IcpMethod m : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    o.method = m;
    const auto r = register_icp(cad, *surface, perturbed(truth), o);
    ASSERT_TRUE(r) << r.error().message;
    report(m == IcpMethod::symmetric ? "bun4->bun0 symmetric, from truth + 5 deg/5 mm"
                                     : "bun4->bun0 point_to_plane, from truth + 5 deg/5 mm",
           *r, truth);
    const auto [deg, mm] = pose_difference(r->T_scan_cad, truth);
    EXPECT_LT(deg, 1.5);
    EXPECT_LT(mm, 3.0);
  }
  o.method = IcpMethod::point_to_plane;
  const auto id = register_icp(cad, *surface, Eigen::Isometry3d::Identity(), o);
  ASSERT_TRUE(id);
  report("bun4->bun0 point_to_plane, from identity (34 deg away; not asserted)", *id, truth);
}

TEST(BunnyData, StanfordBun045OntoBun000) {
  const auto surface = ScanSurface::from_cloud(read(kData + "/bunny/bun000.ply"));
  ASSERT_TRUE(surface);
  geom::PointCloud cad = read(kData + "/bunny/bun045.ply", 3);
  cloud::estimate_normals(cad, {.k_neighbours = 10});
  const Eigen::Isometry3d truth = conf_pose("bun000.ply").inverse() * conf_pose("bun045.ply");
  IcpOptions o;
  o.max_correspondence_mm = 10;
  for (const IcpMethod m : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    o.method = m;
    const auto r = register_icp(cad, *surface, perturbed(truth), o);
    ASSERT_TRUE(r) << r.error().message;
    report(m == IcpMethod::symmetric ? "bun045->bun000 symmetric" : "bun045->bun000 point_to_plane", *r, truth);
    const auto [deg, mm] = pose_difference(r->T_scan_cad, truth);
    EXPECT_LT(deg, 0.5);
    EXPECT_LT(mm, 1.0);
  }
}

TEST(BunnyData, ZipperMeshOntoBun045) {
  auto mesh = mesh::load_mesh(test::read_file(kData + "/bunny/bun_zipper.ply"), {.format = "ply", .units = geom::Units::m});
  ASSERT_TRUE(mesh) << mesh.error().message;
  const Eigen::Isometry3d T_common_045 = conf_pose("bun045.ply");
  const Eigen::Isometry3d truth = T_common_045.inverse();  // CAD (common frame) → bun045
  const auto surface = ScanSurface::from_cloud(read(kData + "/bunny/bun045.ply"));
  ASSERT_TRUE(surface);
  // The range scanner looks along −z of its scan frame: the visible sample from +z covers 1% of
  // the scan at truth, from −z 94% (measured once; the visible sample is what the scanner saw).
  const Vec3 view = T_common_045.linear() * Vec3(0, 0, -1);
  const geom::PointCloud cad = test::visible_sample(mesh->mesh, view, 20000, 1);
  IcpOptions o;
  o.max_correspondence_mm = 10;
  for (const IcpMethod m : {IcpMethod::point_to_plane, IcpMethod::symmetric}) {
    o.method = m;
    const auto r = register_icp(cad, *surface, perturbed(truth), o);
    ASSERT_TRUE(r) << r.error().message;
    report(m == IcpMethod::symmetric ? "bun_zipper (visible) -> bun045 symmetric" : "bun_zipper (visible) -> bun045 point_to_plane",
           *r, truth);
    const auto [deg, mm] = pose_difference(r->T_scan_cad, truth);
    EXPECT_LT(deg, 0.5);
    EXPECT_LT(mm, 1.0);
    const auto g = surface_residuals(cad.points, r->T_scan_cad, *surface, {.gate_mm = 2});
    ASSERT_TRUE(g);
    std::printf("  residuals: rmse %.3f mean %.3f median %.3f p95 %.3f max %.3f mm, coverage %.3f\n", g->stats.rmse_mm,
                g->stats.mean_mm, g->stats.median_mm, g->stats.p95_mm, g->stats.max_mm, g->coverage);
  }
  // Without the visibility constraint: every vertex of the mesh (back of the bunny included).
  geom::PointCloud whole;
  whole.points = mesh->mesh.vertices;
  o.method = IcpMethod::point_to_plane;
  const auto all = register_icp(whole, *surface, perturbed(truth), o);
  ASSERT_TRUE(all);
  report("bun_zipper (all vertices) -> bun045 point_to_plane (not asserted)", *all, truth);
}

}  // namespace
}  // namespace seampath::registration
