// cloud_io on small hand-made inputs (exact values) and on the real scans in SEAMPATH_DATA_DIR.
#include "seampath/cloud/cloud_io.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/cloud/ply_writer.hpp"

namespace seampath::cloud {
namespace {

std::string slurp(const std::string& relative) {
  std::ifstream in(std::string(SEAMPATH_DATA_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CloudIo, XyzDropsAndCountsNanLine) {
  const auto r = cloud::read_cloud("1 2 3\n4 5 6\nnan 0 0\n# comment\n7 8 9\n", cloud::CloudFormat::detect, 1.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->format, cloud::CloudFormat::xyz);
  EXPECT_EQ(r->cloud.points.size(), 3u);
  EXPECT_EQ(r->dropped_non_finite, 1u);
  EXPECT_EQ(r->cloud.points[2], geom::Vec3(7, 8, 9));
  EXPECT_FALSE(r->cloud.has_normals());
}

TEST(CloudIo, XyzWithNormalsScalesPointsOnly) {
  const auto r = cloud::read_cloud("0.001 0.002 0.003 0 0 2\n", cloud::CloudFormat::xyz, 1000.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_TRUE(r->cloud.points[0].isApprox(geom::Vec3(1, 2, 3)));
  ASSERT_TRUE(r->cloud.has_normals());
  EXPECT_EQ(r->cloud.normals[0], geom::Vec3(0, 0, 1));  // re-normalised, not scaled
}

TEST(CloudIo, Errors) {
  EXPECT_EQ(cloud::read_cloud("", cloud::CloudFormat::detect, 1.0).error().kind, cloud::CloudErrorKind::empty);
  EXPECT_EQ(cloud::read_cloud("1 2\n", cloud::CloudFormat::xyz, 1.0).error().kind, cloud::CloudErrorKind::parse);
  EXPECT_EQ(cloud::read_cloud("1 2 x\n", cloud::CloudFormat::xyz, 1.0).error().kind, cloud::CloudErrorKind::parse);
  EXPECT_EQ(cloud::read_cloud("inf 0 0\n", cloud::CloudFormat::xyz, 1.0).error().kind, cloud::CloudErrorKind::no_points);
  EXPECT_EQ(
      cloud::read_cloud("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n2\n",
                 cloud::CloudFormat::detect, 1.0)
          .error()
          .kind,
      cloud::CloudErrorKind::parse);  // no y, z
  EXPECT_EQ(cloud::read_cloud("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                       "property float y\nproperty float z\nend_header\n12345678",
                       cloud::CloudFormat::ply, 1.0)
                .error()
                .kind,
            cloud::CloudErrorKind::parse);  // truncated body
}

geom::PointCloud known_cloud() {
  geom::PointCloud c;
  c.points = {{1.5, -2.25, 3.0}, {100.0, 0.0, -0.5}, {0.125, 7.0, 8.0}};
  c.normals = {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
  return c;
}

TEST(CloudIo, BinaryPlyRoundTrip) {
  const geom::PointCloud c = known_cloud();
  const auto r = cloud::read_cloud(cloud::encode_ply(c), cloud::CloudFormat::detect, 1.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->format, cloud::CloudFormat::ply);
  ASSERT_EQ(r->cloud.points.size(), 3u);
  ASSERT_TRUE(r->cloud.has_normals());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r->cloud.points[i], c.points[i]);  // all exactly representable in float32
    EXPECT_EQ(r->cloud.normals[i], c.normals[i]);
  }
}

// The decode route's clouds carry stripe/row/col columns; ingesting one (e.g. as a merge patch)
// must skip them and keep points and normals.
TEST(CloudIo, BinaryPlyWithExtraScalarColumnsReadsPointsAndNormals) {
  const geom::PointCloud c = known_cloud();
  const std::vector<std::int32_t> stripe = {10, 11, 12};
  const std::vector<float> row = {0.5f, 1.5f, 2.5f};
  const std::vector<cloud::PlyScalarColumn> columns = {{"stripe", std::span<const std::int32_t>(stripe)},
                                                     {"row", std::span<const float>(row)}};
  const auto r = cloud::read_cloud(cloud::encode_ply(c, columns), cloud::CloudFormat::detect, 1.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->cloud.points.size(), 3u);
  ASSERT_TRUE(r->cloud.has_normals());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r->cloud.points[i], c.points[i]);
    EXPECT_EQ(r->cloud.normals[i], c.normals[i]);
  }
}

TEST(CloudIo, AsciiPlySkipsElementsBeforeAndAfterVertex) {
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\ncomment x\r\nelement camera 1\r\nproperty list uchar int ids\r\n"
      "element vertex 2\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
      "property uchar red\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
      "end_header\r\n3 7 8 9\r\n1 2 3 255\r\n4 5 nan 0\r\n3 0 1 2\r\n";
  const auto r = cloud::read_cloud(ply, cloud::CloudFormat::detect, 2.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->declared_points, 2u);
  ASSERT_EQ(r->cloud.points.size(), 1u);
  EXPECT_EQ(r->cloud.points[0], geom::Vec3(2, 4, 6));
  EXPECT_EQ(r->dropped_non_finite, 1u);
}

TEST(CloudIo, BigEndianPlyAndUnusableNormalsAreDropped) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n";
  auto put = [&ply](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (std::size_t i = sizeof v; i-- > 0;) ply.push_back(b[i]);  // reversed: big-endian
  };
  put(1.0), put(2.0), put(3.0), put(0.0f), put(0.0f), put(1.0f);
  put(4.0), put(5.0), put(6.0), put(0.0f), put(0.0f), put(0.0f);  // zero normal
  const auto r = cloud::read_cloud(ply, cloud::CloudFormat::ply, 1.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->cloud.points.size(), 2u);
  EXPECT_EQ(r->cloud.points[1], geom::Vec3(4, 5, 6));
  EXPECT_FALSE(r->cloud.has_normals());  // one unusable normal discards all (re-estimate)
}

// Binary PCD written by hand in the layout PCL's writer uses (point-major float32).
TEST(CloudIo, PcdAsciiAndBinaryRoundTrip) {
  const geom::PointCloud c = known_cloud();
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z normal_x normal_y "
      "normal_z curvature\nSIZE 4 4 4 4 4 4 4\nTYPE F F F F F F F\nCOUNT 1 1 1 1 1 1 1\nWIDTH 3\n"
      "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  std::string ascii = header + "DATA ascii\n";
  std::string binary = header + "DATA binary\n";
  for (std::size_t i = 0; i < 3; ++i) {
    for (double v : {c.points[i].x(), c.points[i].y(), c.points[i].z(), c.normals[i].x(),
                     c.normals[i].y(), c.normals[i].z(), 0.5}) {
      ascii += std::to_string(v) + " ";
      const float f = static_cast<float>(v);
      char b[4];
      std::memcpy(b, &f, 4);
      binary.append(b, 4);
    }
    ascii += "\n";
  }
  for (const std::string& bytes : {ascii, binary}) {
    const auto r = cloud::read_cloud(bytes, cloud::CloudFormat::detect, 1.0);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    EXPECT_EQ(r->format, cloud::CloudFormat::pcd);
    ASSERT_EQ(r->cloud.points.size(), 3u);
    ASSERT_TRUE(r->cloud.has_normals());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(r->cloud.points[i], c.points[i]);
      EXPECT_EQ(r->cloud.normals[i], c.normals[i]);
    }
  }
}

// Organised clouds (HEIGHT > 1) mark missing returns as NaN, as PCL writes them.
TEST(CloudIo, PcdOrganisedNanPointsAreCounted) {
  const auto r = cloud::read_cloud(
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA ascii\n"
      "0 0 1\nnan nan nan\n1 0 1\n1 1 1\n",
      cloud::CloudFormat::detect, 1.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->declared_points, 4u);  // WIDTH × HEIGHT, no POINTS line
  EXPECT_EQ(r->cloud.points.size(), 3u);
  EXPECT_EQ(r->dropped_non_finite, 1u);
  EXPECT_EQ(cloud::read_cloud("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 999999\n"
                       "DATA binary\n0123",
                       cloud::CloudFormat::pcd, 1.0)
                .error()
                .kind,
            cloud::CloudErrorKind::parse);  // truncated, rejected before allocating
}

TEST(CloudIo, StanfordBun000InMillimetres) {
  const auto r = cloud::read_cloud(slurp("bunny/bun000.ply"), cloud::CloudFormat::detect, 1000.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->declared_points, 40256u);  // "element vertex 40256" in the header
  EXPECT_EQ(r->cloud.points.size() + r->dropped_non_finite, 40256u);
  EXPECT_EQ(r->dropped_non_finite, 0u);
  // First vertex line: -0.06325 0.0359793 0.0420873 (m).
  EXPECT_TRUE(r->cloud.points[0].isApprox(geom::Vec3(-63.25, 35.9793, 42.0873), 1e-6));
  const geom::Vec3 extent = r->cloud.bbox().extent();
  EXPECT_GT(extent.maxCoeff(), 100.0);  // a bunny some 150 mm across, not 0.15
  EXPECT_LT(extent.maxCoeff(), 250.0);
}

// Binary PLY with CRLF header lines and RGBA face properties after the vertices.
TEST(CloudIo, WeldTeeCadVerticesAsCloud) {
  const auto r = cloud::read_cloud(slurp("weld_tee/8in10in_tee_01.ply"), cloud::CloudFormat::detect, 1000.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->cloud.points.size(), 32u);                 // "element vertex 32"
  EXPECT_GT(r->cloud.bbox().extent().maxCoeff(), 200.0);  // a 10" (254 mm) tube, not 0.25
}

TEST(CloudIo, WeldTeeScanInMillimetres) {
  const auto r =
      cloud::read_cloud(slurp("weld_tee/table_8in10in_tee_x0y24.pcd"), cloud::CloudFormat::detect, 1000.0);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->declared_points, 65205u);
  EXPECT_EQ(r->cloud.points.size() + r->dropped_non_finite, 65205u);
  EXPECT_TRUE(r->cloud.points[0].isApprox(geom::Vec3(-132.21045, -285.47582, -1.0728973), 1e-6));
}

}  // namespace
}  // namespace seampath::cloud
