// An organised PCD keeps its grid through read_cloud, and organised_mesh triangulates it: a
// hand-made 5 × 4 grid, seen from the sensor at the origin looking along +z, of a plane at
// z = 100 mm (columns 0–2) with a 10 mm step up to z = 110 (columns 3–4) and two NaN holes.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/cloud/cloud_io.hpp"
#include "seampath/scan/organised_mesh.hpp"

namespace seampath::scan {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr int kWidth = 5, kHeight = 4;
// Row-major as the sensor writes it: x = column, y = row (mm).
constexpr float kGrid[kHeight][kWidth][3] = {
    {{0, 0, 100}, {1, 0, 100}, {2, 0, 100}, {3, 0, 110}, {4, 0, 110}},
    {{0, 1, 100}, {kNan, kNan, kNan}, {2, 1, 100}, {3, 1, 110}, {4, 1, 110}},
    {{0, 2, 100}, {1, 2, 100}, {2, 2, 100}, {3, 2, 110}, {4, 2, 110}},
    {{0, 3, 100}, {1, 3, 100}, {2, 3, 100}, {3, 3, 110}, {kNan, kNan, kNan}},
};

// Every point written with the normal (0, 0, −1), towards the sensor; NaN where the point is.
std::string pcd(const char* data, std::size_t width, std::size_t height) {
  std::string out = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\n"
                    "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
                    std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 20\nDATA " + data + "\n";
  for (const auto& row : kGrid) {
    for (const auto& p : row) {
      const float n = std::isnan(p[0]) ? kNan : 1.0f;
      const float v[6] = {p[0], p[1], p[2], 0 * n, 0 * n, -n};
      if (std::strcmp(data, "binary") == 0) {
        out.append(reinterpret_cast<const char*>(v), sizeof v);
      } else {
        char line[128];
        std::snprintf(line, sizeof line, "%g %g %g %g %g %g\n", v[0], v[1], v[2], v[3], v[4], v[5]);
        out += line;
      }
    }
  }
  return out;
}

// Cell (row, col) → kept index, by hand: holes at cells 6 (row 1, col 1) and 19 (row 3, col 4).
std::vector<std::int32_t> expected_cells() {
  std::vector<std::int32_t> cells;
  for (std::int32_t i = 0, kept = 0; i < kWidth * kHeight; ++i) cells.push_back(i == 6 || i == 19 ? -1 : kept++);
  return cells;
}

TEST(OrganisedCloud, PcdKeepsEachKeptPointsGridCell) {
  for (const char* data : {"ascii", "binary"}) {
    SCOPED_TRACE(data);
    const auto r = cloud::read_cloud(pcd(data, kWidth, kHeight), cloud::CloudFormat::detect, 1.0);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    EXPECT_EQ(r->declared_points, 20u);
    EXPECT_EQ(r->dropped_non_finite, 2u);
    ASSERT_EQ(r->cloud.points.size(), 18u);
    ASSERT_TRUE(r->grid.has_value());
    EXPECT_EQ(r->grid->width, kWidth);
    EXPECT_EQ(r->grid->height, kHeight);
    ASSERT_EQ(r->grid->cells, expected_cells());
    for (int row = 0; row < kHeight; ++row) {
      for (int col = 0; col < kWidth; ++col) {
        const std::int32_t i = r->grid->cells[std::size_t(row * kWidth + col)];
        if (i < 0) continue;
        const float* p = kGrid[row][col];
        EXPECT_EQ(r->cloud.points[std::size_t(i)], geom::Vec3(p[0], p[1], p[2])) << row << ", " << col;
      }
    }
  }
}

TEST(OrganisedCloud, UnorganisedInputsHaveNoGrid) {
  const auto one_row = cloud::read_cloud(pcd("ascii", 20, 1), cloud::CloudFormat::pcd, 1.0);
  ASSERT_TRUE(one_row.has_value()) << one_row.error().message;
  EXPECT_EQ(one_row->cloud.points.size(), 18u);
  EXPECT_FALSE(one_row->grid.has_value());
  EXPECT_FALSE(cloud::read_cloud("0 0 1\n1 0 1\n0 1 1\n", cloud::CloudFormat::xyz, 1.0)->grid.has_value());
  EXPECT_FALSE(cloud::read_cloud("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n0 0 1\n",
                          cloud::CloudFormat::ply, 1.0)
                   ->grid.has_value());
}

// Per 2×2 cell (row r, col c; rows 0–2, cols 0–3), triangles with all corners present:
//   c = 0: r0 → 1 (hole at its (1, 1) corner), r1 → 0 (hole shared by both), r2 → 2
//   c = 1: r0 → 0, r1 → 1, r2 → 2
//   c = 2: 2 each, but every one has corners on both sides of the 10 mm step → 0 when not bridged
//   c = 3: r0 → 2, r1 → 2, r2 → 1 (hole at (3, 4))
// 11 triangles, or 11 + 6 = 17 with a limit above the step.
TEST(OrganisedCloud, MeshHasTwoTrianglesPerFullCellAndDoesNotBridgeTheStep) {
  const auto r = cloud::read_cloud(pcd("binary", kWidth, kHeight), cloud::CloudFormat::pcd, 1.0);
  ASSERT_TRUE(r.has_value() && r->grid.has_value());
  const geom::TriangleMesh mesh = organised_mesh(r->cloud, *r->grid);
  EXPECT_EQ(mesh.vertices, r->cloud.points);  // the cloud's points, index for index
  ASSERT_EQ(mesh.triangles.size(), 11u);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const double z = mesh.vertices[std::size_t(t[0])].z();
    EXPECT_EQ(mesh.vertices[std::size_t(t[1])].z(), z);  // all corners on one side of the step
    EXPECT_EQ(mesh.vertices[std::size_t(t[2])].z(), z);
  }
  EXPECT_EQ(organised_mesh(r->cloud, *r->grid, 2.0).triangles.size(), 11u);
  EXPECT_EQ(organised_mesh(r->cloud, *r->grid, 10.5).triangles.size(), 17u);  // the step bridged
}

// The faces agree with the normals the cloud carries, or face the viewpoint without any.
TEST(OrganisedCloud, MeshIsWoundTowardsTheNormals) {
  const auto r = cloud::read_cloud(pcd("ascii", kWidth, kHeight), cloud::CloudFormat::pcd, 1.0);
  ASSERT_TRUE(r.has_value() && r->grid.has_value());
  ASSERT_TRUE(r->cloud.has_normals());
  auto faces = [&](const geom::PointCloud& cloud, const geom::Vec3& viewpoint) {
    const geom::TriangleMesh mesh = organised_mesh(cloud, *r->grid, kDefaultMaxDepthJumpMm, viewpoint);
    EXPECT_EQ(mesh.face_normals.size(), 11u);
    return mesh.face_normals;
  };
  for (const geom::Vec3& n : faces(r->cloud, geom::Vec3::Zero())) EXPECT_TRUE(n.isApprox(geom::Vec3(0, 0, -1))) << n.transpose();
  geom::PointCloud flipped = r->cloud;
  for (geom::Vec3& n : flipped.normals) n = -n;
  for (const geom::Vec3& n : faces(flipped, geom::Vec3::Zero())) EXPECT_TRUE(n.isApprox(geom::Vec3(0, 0, 1))) << n.transpose();
  geom::PointCloud bare = r->cloud;
  bare.normals.clear();
  for (const geom::Vec3& n : faces(bare, geom::Vec3(0, 0, 300))) EXPECT_TRUE(n.isApprox(geom::Vec3(0, 0, 1))) << n.transpose();
}

}  // namespace
}  // namespace seampath::scan
