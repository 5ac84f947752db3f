// load_mesh on the real meshes in tests/data (see its README.md).
#include "seampath/mesh/mesh_loading.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace seampath::mesh {
namespace {

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path data(const char* rel) { return std::filesystem::path(SEAMPATH_DATA_DIR) / rel; }

// Independent reference: the vertex extents read straight from the ASCII PLY's vertex lines.
geom::Aabb ascii_ply_vertex_box(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t count = 0;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    if (line.rfind("element vertex ", 0) == 0) count = std::stoul(line.substr(15));
  }
  geom::Aabb box;
  for (std::size_t i = 0; i < count && std::getline(in, line); ++i) {
    std::istringstream fields(line);
    geom::Vec3 p;
    fields >> p.x() >> p.y() >> p.z();
    box.extend(p);
  }
  return box;
}

TEST(MeshLoadingData, StanfordBunnyInMetres) {
  const auto path = data("bunny/bun_zipper.ply");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing (tests/data is part of the repository)";
  const std::string bytes = read_file(path);
  auto r = mesh::load_mesh(bytes, {.units = geom::Units::m});
  ASSERT_TRUE(r) << r.error().message;
  const mesh::MeshReport& rep = r->report;
  EXPECT_EQ(rep.input_vertices, 35947u);
  EXPECT_EQ(rep.input_triangles, 69451u);
  EXPECT_EQ(rep.triangles + rep.dropped_triangles, 69451u);
  // Counted independently from the file's face list (a short script): its faces reference
  // 34,834 of the 35,947 vertices (all at distinct positions), none repeats a vertex, and the
  // surface is open at the base (223 edges with one face) without fins.
  EXPECT_EQ(rep.dropped_triangles, 0u);
  EXPECT_EQ(rep.vertices, 34834u);
  EXPECT_EQ(rep.boundary_edges, 223u);
  EXPECT_EQ(rep.non_manifold_edges, 0u);
  EXPECT_EQ(rep.warnings, std::vector<std::string>{"open mesh: 223 boundary edges"});
  std::cout << "bun_zipper: vertices " << rep.vertices << ", triangles " << rep.triangles << ", dropped "
            << rep.dropped_triangles << ", boundary edges " << rep.boundary_edges << ", non-manifold "
            << rep.non_manifold_edges << '\n';

  const geom::Aabb expected = ascii_ply_vertex_box(bytes);
  const geom::Aabb box = r->mesh.bbox();
  // assimp reads float32: 1e-6 m relative at most, i.e. well under 1e-3 mm on a 0.2 m part.
  EXPECT_LT((box.min - 1000.0 * expected.min).cwiseAbs().maxCoeff(), 1e-3) << box.min.transpose();
  EXPECT_LT((box.max - 1000.0 * expected.max).cwiseAbs().maxCoeff(), 1e-3) << box.max.transpose();
}

TEST(MeshLoadingData, StanfordBunnyLowResolution) {
  const auto path = data("bunny/bun_zipper_res2.ply");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing (tests/data is part of the repository)";
  auto r = mesh::load_mesh(read_file(path), {.format = "ply", .units = geom::Units::m});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.input_triangles, 16301u);
  EXPECT_EQ(r->report.triangles + r->report.dropped_triangles, 16301u);
  EXPECT_LE(r->report.vertices, 8171u);
}

TEST(MeshLoadingData, RangeScanPlyHasNoTriangles) {
  // bun000.ply holds only vertices and a range_grid element: a scan, not a CAD model.
  const auto path = data("bunny/bun000.ply");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing (tests/data is part of the repository)";
  auto r = mesh::load_mesh(read_file(path), {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, mesh::LoadErrorCode::no_triangles) << r.error().message;
}

TEST(MeshLoadingData, WeldTeeBinaryPlyWithCrlfHeaderAndFaceColours) {
  const auto path = data("weld_tee/8in10in_tee_01.ply");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing (tests/data is part of the repository)";
  auto r = mesh::load_mesh(read_file(path), {.units = geom::Units::m});
  ASSERT_TRUE(r) << r.error().message;
  const mesh::MeshReport& rep = r->report;
  EXPECT_EQ(rep.input_vertices, 32u);
  EXPECT_EQ(rep.input_triangles, 64u);
  const geom::Vec3 extent = r->mesh.bbox().extent();
  std::cout << "tee: vertices " << rep.vertices << ", triangles " << rep.triangles << ", dropped "
            << rep.dropped_triangles << ", boundary edges " << rep.boundary_edges << ", non-manifold "
            << rep.non_manifold_edges << ", bbox " << r->mesh.bbox().min.transpose() << " .. "
            << r->mesh.bbox().max.transpose() << '\n';
  EXPECT_EQ(rep.vertices, 32u);
  EXPECT_EQ(rep.triangles, 64u);
  EXPECT_EQ(rep.boundary_edges, 0u);
  EXPECT_EQ(rep.non_manifold_edges, 0u);
  // A 2" x 2" square tube: both tubes share y, which spans 50.8 mm.
  EXPECT_NEAR(extent.y(), 50.8, 0.5) << extent.transpose();
}

}  // namespace
}  // namespace seampath::mesh
