// binary_compressed PCD written by PCL itself (pcl::io::savePCDFileBinaryCompressed, PCL's own
// LZF encoder) read back by cloud_io (liblzf's decoder): the same points, organised grid and
// NaN holes included. PCL stays in this test; the reader links no PCL.
#include "seampath/cloud/cloud_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

namespace seampath::cloud {
namespace {

std::string pcl_compressed_bytes(const pcl::PointCloud<pcl::PointNormal>& in) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("seampath-pcd-" + std::to_string(std::random_device{}()) + ".pcd");
  EXPECT_EQ(pcl::io::savePCDFileBinaryCompressed(path.string(), in), 0);
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  return bytes;
}

TEST(PcdCompressed, PclsOwnFilesReadBackExactly) {
  pcl::PointCloud<pcl::PointNormal> in;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2, 2);
  for (int i = 0; i < 1000; ++i) {
    pcl::PointNormal p;
    p.x = u(rng), p.y = u(rng), p.z = 5 + u(rng);
    const float len = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    p.normal_x = -p.x / len, p.normal_y = -p.y / len, p.normal_z = -p.z / len;
    if (i % 7 == 3) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();  // a hole
    in.push_back(p);
  }
  in.width = 40;  // organised: 25 rows of 40 (push_back made it one row)
  in.height = 25;
  in.is_dense = false;
  const std::string bytes = pcl_compressed_bytes(in);
  ASSERT_NE(bytes.find("DATA binary_compressed"), std::string::npos);

  const auto r = read_cloud(bytes, CloudFormat::detect, 1.0);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->format, CloudFormat::pcd);
  EXPECT_EQ(r->declared_points, 1000u);
  ASSERT_TRUE(r->grid);
  EXPECT_EQ(r->grid->width, 40);
  EXPECT_EQ(r->grid->height, 25);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::int32_t cell = r->grid->cells[i];
    if (i % 7 == 3) {
      EXPECT_EQ(cell, -1) << i;
      continue;
    }
    ASSERT_GE(cell, 0) << i;
    const auto& q = r->cloud.points[static_cast<std::size_t>(cell)];
    EXPECT_EQ(q.x(), double(in[i].x)) << i;  // float → double: exact
    EXPECT_EQ(q.y(), double(in[i].y)) << i;
    EXPECT_EQ(q.z(), double(in[i].z)) << i;
    ++kept;
  }
  EXPECT_EQ(r->cloud.points.size(), kept);
  EXPECT_EQ(r->dropped_non_finite, in.size() - kept);
  ASSERT_TRUE(r->cloud.has_normals());
}

TEST(PcdCompressed, CorruptDataIsAnErrorNotACrash) {
  pcl::PointCloud<pcl::PointNormal> in;
  for (int i = 0; i < 200; ++i) {
    pcl::PointNormal p;
    p.x = float(i), p.y = 0.5f * float(i), p.z = 1;
    p.normal_x = 0, p.normal_y = 0, p.normal_z = 1;
    in.push_back(p);
  }
  std::string bytes = pcl_compressed_bytes(in);
  const std::size_t data = bytes.find("DATA binary_compressed\n") + std::string("DATA binary_compressed\n").size();
  ASSERT_LT(data + 16, bytes.size());
  std::string broken = bytes;
  for (std::size_t i = data + 8; i < broken.size(); ++i) broken[i] = char(0xE0);  // back-references before the start
  const auto r = read_cloud(broken, CloudFormat::pcd, 1.0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, CloudErrorKind::parse);
  const auto ok = read_cloud(bytes, CloudFormat::pcd, 1.0);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->cloud.points.size(), 200u);
  EXPECT_EQ(ok->cloud.points[199], geom::Vec3(199, 99.5, 1));
}

}  // namespace
}  // namespace seampath::cloud
