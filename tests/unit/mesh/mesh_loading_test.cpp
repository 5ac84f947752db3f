// load_mesh on small meshes written out byte by byte, so every expectation is countable by hand.
#include "seampath/mesh/mesh_loading.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>
#include <cstring>
#include <sstream>

namespace seampath::mesh {
namespace {

using geom::Vec3;
using Tri = std::array<int, 3>;

// Unit cube, corner i at (i&1, i>>1&1, i>>2&1); faces counter-clockwise seen from outside.
const std::vector<Vec3> kCube = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
const std::vector<Tri> kCubeTris = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};

// A soup: every facet repeats its three corners, as STL does.
std::string ascii_stl(const std::vector<Vec3>& v, const std::vector<Tri>& tris) {
  std::ostringstream s;
  s << "solid test\n";
  for (const auto& t : tris) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int i : t) s << "   vertex " << v[i].x() << ' ' << v[i].y() << ' ' << v[i].z() << '\n';
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid test\n";
  return s.str();
}

// 80-byte header, uint32 count, then per triangle: normal, 3 corners (12 floats) and a uint16.
std::string binary_stl(const std::vector<Vec3>& v, const std::vector<Tri>& tris, std::string header = "") {
  header.resize(80, ' ');
  std::string out = header;
  const auto n = static_cast<std::uint32_t>(tris.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float f[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) f[3 + 3 * k + c] = static_cast<float>(v[t[k]][c]);
    }
    out.append(reinterpret_cast<const char*>(f), sizeof f);
    out.append(2, '\0');
  }
  EXPECT_EQ(out.size(), 84 + 50 * tris.size());
  return out;
}

// Each face normal must point away from the centroid of the (convex) mesh.
void expect_outward_unit_normals(const geom::TriangleMesh& m) {
  ASSERT_EQ(m.face_normals.size(), m.triangles.size());
  Vec3 centre = Vec3::Zero();
  for (const auto& p : m.vertices) centre += p / static_cast<double>(m.vertices.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    EXPECT_NEAR(m.face_normals[i].norm(), 1.0, 1e-12);
    EXPECT_GT(m.face_normals[i].dot(c - centre), 0.0) << "triangle " << i;
  }
}

void expect_box(const geom::TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const auto box = m.bbox();
  EXPECT_LT((box.min - lo).cwiseAbs().maxCoeff(), 1e-9) << box.min.transpose();
  EXPECT_LT((box.max - hi).cwiseAbs().maxCoeff(), 1e-9) << box.max.transpose();
}

void expect_closed_cube(const mesh::LoadedMesh& m) {
  EXPECT_EQ(m.report.input_vertices, 36u);
  EXPECT_EQ(m.report.input_triangles, 12u);
  EXPECT_EQ(m.report.vertices, 8u);
  EXPECT_EQ(m.mesh.vertices.size(), 8u);
  EXPECT_EQ(m.report.triangles, 12u);
  EXPECT_EQ(m.report.dropped_triangles, 0u);
  EXPECT_EQ(m.report.boundary_edges, 0u);
  EXPECT_EQ(m.report.non_manifold_edges, 0u);
  EXPECT_TRUE(m.report.warnings.empty());
  expect_outward_unit_normals(m.mesh);
}

mesh::LoadErrorCode error_of(std::string_view bytes, mesh::LoadOptions options = {}) {
  auto r = mesh::load_mesh(bytes, options);
  EXPECT_FALSE(r.has_value());
  return r ? mesh::LoadErrorCode::parse_error : r.error().code;
}

TEST(MeshLoading, AsciiStlCubeIsWeldedToEightVertices) {
  auto r = mesh::load_mesh(ascii_stl(kCube, kCubeTris), {});
  ASSERT_TRUE(r) << r.error().message;
  expect_closed_cube(*r);
  expect_box(r->mesh, Vec3::Zero(), Vec3::Ones());
}

TEST(MeshLoading, UnitsScaleToMillimetres) {
  auto m = mesh::load_mesh(ascii_stl(kCube, kCubeTris), {.units = geom::Units::m});
  ASSERT_TRUE(m) << m.error().message;
  expect_box(m->mesh, Vec3::Zero(), Vec3::Constant(1000.0));
  auto in = mesh::load_mesh(ascii_stl(kCube, kCubeTris), {.format = "stl", .units = geom::Units::in});
  ASSERT_TRUE(in) << in.error().message;
  expect_box(in->mesh, Vec3::Zero(), Vec3::Constant(25.4));
}

TEST(MeshLoading, BinaryStlCube) {
  auto r = mesh::load_mesh(binary_stl(kCube, kCubeTris), {});
  ASSERT_TRUE(r) << r.error().message;
  expect_closed_cube(*r);
  expect_box(r->mesh, Vec3::Zero(), Vec3::Ones());
  // Some exporters start the binary header with "solid"; the size still says binary.
  auto solid = mesh::load_mesh(binary_stl(kCube, kCubeTris, "solid exported"), {});
  ASSERT_TRUE(solid) << solid.error().message;
  expect_closed_cube(*solid);
}

TEST(MeshLoading, ObjQuadBecomesTwoOpenTriangles) {
  auto r = mesh::load_mesh("# quad\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n", {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.triangles, 2u);
  EXPECT_EQ(r->report.vertices, 4u);
  EXPECT_EQ(r->report.boundary_edges, 4u);  // the diagonal is shared, the four sides are not
  EXPECT_EQ(r->report.non_manifold_edges, 0u);
  EXPECT_EQ(r->report.warnings, std::vector<std::string>{"open mesh: 4 boundary edges"});
  for (const auto& n : r->mesh.face_normals) EXPECT_TRUE(n.isApprox(Vec3::UnitZ()));
}

TEST(MeshLoading, OffTetrahedronIsClosedWithOutwardNormals) {
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  auto r = mesh::load_mesh(off, {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.vertices, 4u);
  EXPECT_EQ(r->report.triangles, 4u);
  EXPECT_EQ(r->report.boundary_edges, 0u);
  EXPECT_EQ(r->report.non_manifold_edges, 0u);
  expect_outward_unit_normals(r->mesh);
}

TEST(MeshLoading, PlyDegenerateTrianglesAreDroppedAndCounted) {
  // Triangles 0 and 1 form a square; 2 repeats a vertex; 3 has collinear corners (zero area).
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0\n3 0 1 2\n3 0 2 3\n3 0 0 1\n3 0 4 2\n";
  auto r = mesh::load_mesh(ply, {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.input_triangles, 4u);
  EXPECT_EQ(r->report.triangles, 2u);
  EXPECT_EQ(r->report.dropped_triangles, 2u);
  EXPECT_EQ(r->report.vertices, 4u);  // vertex 4 was used only by the dropped triangle
  EXPECT_EQ(r->report.boundary_edges, 4u);
  ASSERT_FALSE(r->report.warnings.empty());
  EXPECT_EQ(r->report.warnings.front(), "dropped 2 degenerate triangles");
}

TEST(MeshLoading, ThreeTrianglesOnOneEdgeAreNonManifold) {
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  auto r = mesh::load_mesh(ascii_stl(v, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.vertices, 5u);
  EXPECT_EQ(r->report.non_manifold_edges, 1u);
  EXPECT_EQ(r->report.boundary_edges, 6u);  // two free edges per triangle
  EXPECT_EQ(r->report.warnings, (std::vector<std::string>{"open mesh: 6 boundary edges", "1 non-manifold edge"}));
}

TEST(MeshLoading, Errors) {
  EXPECT_EQ(error_of(""), mesh::LoadErrorCode::empty_input);
  EXPECT_EQ(error_of(ascii_stl(kCube, kCubeTris), {.format = "dxf"}), mesh::LoadErrorCode::unsupported_format);
  const std::string nan = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n"
                          "endloop\nendfacet\nendsolid t\n";
  EXPECT_EQ(error_of(nan), mesh::LoadErrorCode::non_finite);
  const std::vector<Vec3> inf = {{0, 0, 0}, {1, 0, 0}, {0, std::numeric_limits<double>::infinity(), 0}};
  EXPECT_EQ(error_of(binary_stl(inf, {{0, 1, 2}})), mesh::LoadErrorCode::non_finite);
  EXPECT_EQ(error_of("solid empty\nendsolid empty\n"), mesh::LoadErrorCode::no_triangles);
  EXPECT_EQ(error_of(ascii_stl({{0, 0, 0}, {1, 1, 1}}, {{0, 1, 1}})), mesh::LoadErrorCode::no_triangles);
}

TEST(MeshLoading, GarbageIsAParseErrorWithoutAssimpsFileName) {
  for (const auto* format : {"", "stl", "ply", "glb"}) {
    auto r = mesh::load_mesh(std::string("\x01\x02\x03garbage\xff\xfe\x00", 13), {.format = format});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, mesh::LoadErrorCode::parse_error) << format;
    EXPECT_FALSE(r.error().message.empty());
    EXPECT_EQ(r.error().message.find("$$$"), std::string::npos) << r.error().message;
    EXPECT_LE(r.error().message.size(), 200u);
  }
}

TEST(MeshLoading, TriangleLimit) {
  std::vector<Vec3> v;
  std::vector<Tri> tris;
  for (int i = 0; i < 13; ++i) {
    v.insert(v.end(), {{double(i), 0, 0}, {i + 1.0, 0, 0}, {double(i), 1, 0}});
    tris.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  EXPECT_EQ(error_of(ascii_stl(v, tris), {.max_triangles = 12}), mesh::LoadErrorCode::too_many_triangles);
  EXPECT_EQ(error_of(binary_stl(v, tris), {.max_triangles = 12}), mesh::LoadErrorCode::too_many_triangles);
  auto at_limit = mesh::load_mesh(binary_stl(v, tris), {.max_triangles = 13});
  ASSERT_TRUE(at_limit) << at_limit.error().message;
  EXPECT_EQ(at_limit->report.triangles, 13u);
}

TEST(MeshLoading, AssimpWritesNothingToStdout) {
  testing::internal::CaptureStdout();
  (void)mesh::load_mesh(ascii_stl(kCube, kCubeTris), {});
  (void)mesh::load_mesh("garbage that no reader takes", {});
  (void)mesh::load_mesh("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", {});
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

TEST(MeshLoading, MediaTypesAndUnits) {
  EXPECT_EQ(mesh::format_from_media_type("model/stl"), "stl");
  EXPECT_EQ(mesh::format_from_media_type("application/sla"), "stl");
  EXPECT_EQ(mesh::format_from_media_type("Model/X.STL-Binary; charset=binary"), "stl");
  EXPECT_EQ(mesh::format_from_media_type("model/obj"), "obj");
  EXPECT_EQ(mesh::format_from_media_type("application/x-ply"), "ply");
  EXPECT_EQ(mesh::format_from_media_type("model/x-ply"), "ply");
  EXPECT_EQ(mesh::format_from_media_type("model/gltf+json"), "gltf");
  EXPECT_EQ(mesh::format_from_media_type("model/gltf-binary"), "glb");
  EXPECT_EQ(mesh::format_from_media_type("model/3mf"), "3mf");
  EXPECT_EQ(mesh::format_from_media_type("application/vnd.ms-package.3dmanufacturing-3dmodel+xml"), "3mf");
  EXPECT_EQ(mesh::format_from_media_type("application/x-off"), "off");
  EXPECT_EQ(mesh::format_from_media_type("model/x-off"), "off");
  EXPECT_EQ(mesh::format_from_media_type("text/plain"), "");
  EXPECT_EQ(mesh::format_from_media_type("application/octet-stream"), "");
  EXPECT_EQ(mesh::format_from_media_type(""), "");
  for (geom::Units u : {geom::Units::mm, geom::Units::m, geom::Units::in}) EXPECT_EQ(geom::parse_units(to_string(u)), u);
  EXPECT_EQ(geom::parse_units("cm"), std::nullopt);
  EXPECT_EQ(geom::parse_units(""), std::nullopt);
  EXPECT_EQ(geom::mm_per_unit(geom::Units::mm), 1.0);
  EXPECT_EQ(geom::mm_per_unit(geom::Units::m), 1000.0);
  EXPECT_EQ(geom::mm_per_unit(geom::Units::in), 25.4);
}

}  // namespace
}  // namespace seampath::mesh
