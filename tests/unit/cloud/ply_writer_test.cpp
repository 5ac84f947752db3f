// The binary PLY cloud writer with extra per-vertex scalar columns: the header declares them in
// order after the coordinates and normals, and each vertex record carries their bytes.
#include "seampath/cloud/ply_writer.hpp"

#include "seampath/cloud/cloud_io.hpp"

#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace seampath::cloud {
namespace {

template <class T>
T read_at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

TEST(PlyColumns, HeaderNamesTheColumnsAndEachVertexCarriesTheirValues) {
  geom::PointCloud c;
  c.points = {{1, 2, 3}, {-4.5, 5.25, 6}};
  c.normals = {{0, 0, 1}, {1, 0, 0}};
  const std::vector<std::int32_t> stripe = {17, -3};
  const std::vector<float> row = {100.25f, 7.5f};
  const std::vector<PlyScalarColumn> columns = {{"stripe", std::span<const std::int32_t>(stripe)},
                                               {"row", std::span<const float>(row)}};
  const std::string ply = encode_ply(c, columns);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property int stripe\nproperty float row\nend_header\n";
  ASSERT_EQ(ply.substr(0, header.size()), header);
  constexpr std::size_t record = 6 * 4 + 4 + 4;
  ASSERT_EQ(ply.size(), header.size() + 2 * record);
  const std::size_t second = header.size() + record;  // the second vertex, read field by field
  EXPECT_EQ(read_at<float>(ply, second + 0), -4.5f);
  EXPECT_EQ(read_at<float>(ply, second + 4), 5.25f);
  EXPECT_EQ(read_at<float>(ply, second + 8), 6.0f);
  EXPECT_EQ(read_at<float>(ply, second + 12), 1.0f);
  EXPECT_EQ(read_at<std::int32_t>(ply, second + 24), -3);
  EXPECT_EQ(read_at<float>(ply, second + 28), 7.5f);
  EXPECT_EQ(read_at<std::int32_t>(ply, header.size() + 24), 17);
}

TEST(PlyColumns, WithoutColumnsOrNormalsTheRecordIsJustXyz) {
  geom::PointCloud c;
  c.points = {{1, 2, 3}};
  const std::string ply = encode_ply(c, {});
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex 1\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n";
  ASSERT_EQ(ply.size(), header.size() + 12);
  EXPECT_EQ(ply.substr(0, header.size()), header);
  EXPECT_EQ(read_at<float>(ply, header.size() + 8), 3.0f);
}

TEST(PlyColumns, AColumnOfTheWrongLengthIsRefused) {
  geom::PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<std::int32_t> one = {1};
  const std::vector<PlyScalarColumn> columns = {{"stripe", std::span<const std::int32_t>(one)}};
  EXPECT_THROW((void)encode_ply(c, columns), std::invalid_argument);
}

// A mesh with a normal per vertex (a stripe scan's grid normals): nx ny nz follow x y z in each
// vertex record, the faces after; the cloud reader gives the points and normals back.
TEST(PlyMesh, VertexNormalsFollowTheCoordinatesAndReadBack) {
  geom::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 5}};
  m.triangles = {{0, 1, 2}};
  const std::vector<geom::Vec3> n = {{0, 0, 1}, {0, 0.6, 0.8}, {1, 0, 0}};
  const std::string bytes = encode_ply(m, n);
  const std::size_t body = bytes.find("end_header\n") + 11;
  ASSERT_NE(bytes.find("property float nx\nproperty float ny\nproperty float nz\nelement face 1"), std::string::npos);
  EXPECT_EQ(bytes.size(), body + 3 * 6 * 4 + 1 + 3 * 4);  // three 6-float vertices, one face
  EXPECT_FLOAT_EQ(read_at<float>(bytes, body + 1 * 24 + 20), 0.8f);  // vertex 1's nz
  EXPECT_FLOAT_EQ(read_at<float>(bytes, body + 2 * 24 + 8), 5.0f);   // vertex 2's z
  const auto read = read_cloud(bytes, CloudFormat::ply, 1.0);
  ASSERT_TRUE(read);
  ASSERT_EQ(read->cloud.normals.size(), 3u);
  EXPECT_NEAR(read->cloud.normals[1].y(), 0.6, 1e-6);
  EXPECT_NEAR(read->cloud.points[2].z(), 5.0, 1e-6);
  EXPECT_EQ(encode_ply(m), encode_ply(m, {}));  // none: x y z only, as before
  EXPECT_THROW(encode_ply(m, std::vector<geom::Vec3>(2)), std::invalid_argument);
}

}  // namespace
}  // namespace seampath::cloud
