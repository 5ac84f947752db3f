// Real data: the welded square-tube tee's CAD against its real LiDAR scan on the welding table
// (table and clamps in the scene, ~1.5 mm noise), from the nominal placement of the data README
// (x = 0, y = −609.6, z = 25.4 mm, yaw 0; truth within ~1 mm and 1° of it).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/residuals.hpp"
#include "seampath/cloud/cloud_io.hpp"
#include "synthetic_parts.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;
const std::string kDir = std::string(SEAMPATH_DATA_DIR) + "/weld_tee/";

TEST(WeldTeeData, CadOntoTableScanFromNominal) {
  auto mesh = mesh::load_mesh(test::read_file(kDir + "8in10in_tee_01.ply"), {.format = "ply", .units = geom::Units::m});
  ASSERT_TRUE(mesh) << mesh.error().message;
  auto read = cloud::read_cloud(test::read_file(kDir + "table_8in10in_tee_x0y24.pcd"), cloud::CloudFormat::detect, 1000);
  ASSERT_TRUE(read) << read.error().message;
  Eigen::Isometry3d nominal = Eigen::Isometry3d::Identity();
  nominal.translation() = Vec3(0, -609.6, 25.4);
  // The scene holds the table and clamps: keep a box around the part at its nominal pose, 30 mm
  // wider than the part on every side (the gate and the kernel deal with what is left).
  geom::Aabb box = geom::transformed(mesh->mesh, nominal).bbox();
  box.min -= Vec3::Constant(30), box.max += Vec3::Constant(30);
  geom::PointCloud cropped;
  for (const Vec3& p : read->cloud.points)
    if ((p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all()) cropped.points.push_back(p);
  const auto surface = ScanSurface::from_cloud(cropped, {.plane_neighbours = 30});
  ASSERT_TRUE(surface) << surface.error().message;
  // The LiDAR saw the part from above and from +y (the scan holds the tops and the +y faces,
  // no −y face and no tube end): the CAD surface visible looking down and towards −y.
  const geom::PointCloud cad = test::visible_sample(mesh->mesh, Vec3(0, -1, -1), 20000, 1);
  // An independent reference for z: the table top (scan points beside the part, below its top
  // face), on which the part rests; nominally the part's bottom is at z = 0.
  std::vector<double> table;
  for (const Vec3& p : cropped.points)
    if (p.z() < 15 && (p.y() < -640 || p.y() > -575)) table.push_back(p.z());
  std::nth_element(table.begin(), table.begin() + static_cast<std::ptrdiff_t>(table.size() / 2), table.end());
  const double table_z = table[table.size() / 2];
  std::printf("table top at z = %.2f mm (%zu points): the part sits that far from its nominal height\n", table_z,
              table.size());
  const geom::Aabb part = mesh->mesh.bbox();
  std::printf("tee CAD %zu triangles, box [%.1f %.1f %.1f]..[%.1f %.1f %.1f] mm; scan %zu points, %zu in the crop box, "
              "spacing %.2f mm\n",
              mesh->mesh.triangles.size(), part.min.x(), part.min.y(), part.min.z(), part.max.x(), part.max.y(),
              part.max.z(), read->cloud.points.size(), cropped.points.size(), surface->spacing_mm());
  IcpOptions o;
  o.max_correspondence_mm = 10;
  o.min_kernel_scale_mm = 1.5;  // the scanner's noise
  // The last run: point-to-plane with degeneracy-aware updates (x stays at the nominal).
  for (int run = 0; run < 4; ++run) {
    const IcpMethod m = run == 1 ? IcpMethod::symmetric : run == 2 ? IcpMethod::point_to_point : IcpMethod::point_to_plane;
    o.method = m;
    o.freeze_weak_directions = run == 3;
    o.max_iterations = m == IcpMethod::point_to_point ? 200 : 100;
    const auto r = register_icp(cad, *surface, nominal, o);
    ASSERT_TRUE(r) << r.error().message;
    const auto [deg, mm] = pose_difference(r->T_scan_cad, nominal);
    const Vec3 t = r->T_scan_cad.translation() - nominal.translation();
    std::printf("tee %s: %.3f deg, %.3f mm from nominal (dx %.2f dy %.2f dz %.2f), %d iterations (%s), fitness %.3f, "
                "rmse %.3f mm, %.1f ms\n",
                run == 3 ? "point_to_plane, weak directions frozen"
                : m == IcpMethod::point_to_plane ? "point_to_plane" : m == IcpMethod::symmetric ? "symmetric" : "point_to_point",
                deg, mm, t.x(), t.y(), t.z(), r->iterations, to_string(r->stop), r->fitness, r->rmse_mm, r->timing.total_ms);
    std::printf("  %s\n", r->stop_message.c_str());
    for (const auto& w : r->warnings) std::printf("  warning: %s\n", w.c_str());
    const Eigen::Matrix<double, 6, 1> weakest = r->conditioning.eigenvectors.col(0);
    std::printf("  conditioning: λmin/λmax %.3g, weakest direction rotation [%.2f %.2f %.2f] translation [%.2f %.2f %.2f]\n",
                r->conditioning.ratio, weakest(0), weakest(1), weakest(2), weakest(3), weakest(4), weakest(5));
    // The data put the part 5 mm below its nominal height (the table top is there too), so the
    // "within 2 mm of nominal" of the issue cannot hold in z; z is checked against the table, y
    // (fixed by the +y faces) against nominal, x (fixed only by face borders: no tube end and no
    // x-facing face was scanned) loosely.
    EXPECT_LT(deg, 1.5);
    EXPECT_NEAR(t.z(), table_z, 1.0);
    EXPECT_LT(std::abs(t.y()), 2.0);
    EXPECT_LT(std::abs(t.x()), 6.0);
    // Along the weak x direction the point-to-point updates may keep creeping (a few µm per
    // iteration); the linear objectives must meet a stopping rule, a cycle included (on ICP's
    // default subsample point-to-plane's pose ends alternating between two poses; with 4,000
    // points it cycled through 5, with 2,500 through 10).
    if (run != 2) {
      EXPECT_TRUE(r->converged) << r->stop_message;
    }
    // …and the registration says so: sliding along x is the weakly constrained direction.
    ASSERT_FALSE(r->conditioning.weak.empty());
    EXPECT_TRUE(r->conditioning.weak[0].translation);
    EXPECT_GT(std::abs(r->conditioning.weak[0].axis.x()), 0.95);
    const auto g = surface_residuals(cad.points, r->T_scan_cad, *surface, {.gate_mm = 5});
    ASSERT_TRUE(g);
    std::printf("  residuals (gate 5 mm): rmse %.3f mean %.3f median %.3f p95 %.3f max %.3f mm, coverage %.3f (%zu excluded)\n",
                g->stats.rmse_mm, g->stats.mean_mm, g->stats.median_mm, g->stats.p95_mm, g->stats.max_mm, g->coverage,
                g->excluded);
  }
}

}  // namespace
}  // namespace seampath::registration
