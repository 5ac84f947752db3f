#include "seampath/geometry/ply.hpp"

#include <bit>
#include <cstdint>
#include <cstring>

namespace seampath::geom {
namespace {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");

void put_float(std::string& out, double value) {
  const float f = static_cast<float>(value);
  char bytes[sizeof f];
  std::memcpy(bytes, &f, sizeof f);
  out.append(bytes, sizeof f);
}

}  // namespace

std::string encode_ply(const PointCloud& cloud) {
  const bool normals = cloud.has_normals();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex ";
  out += std::to_string(cloud.points.size());
  out += "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "end_header\n";
  out.reserve(out.size() + cloud.points.size() * (normals ? 24 : 12));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_float(out, cloud.points[i][k]);
    if (normals) {
      for (int k = 0; k < 3; ++k) put_float(out, cloud.normals[i][k]);
    }
  }
  return out;
}

std::string encode_ply(const TriangleMesh& mesh) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex ";
  out += std::to_string(mesh.vertices.size());
  out += "\nproperty float x\nproperty float y\nproperty float z\nelement face ";
  out += std::to_string(mesh.triangles.size());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) put_float(out, v[k]);
  }
  for (const auto& t : mesh.triangles) {
    out.push_back(static_cast<char>(3));
    for (int k = 0; k < 3; ++k) {
      const std::int32_t i = t[k];
      char bytes[sizeof i];
      std::memcpy(bytes, &i, sizeof i);
      out.append(bytes, sizeof i);
    }
  }
  return out;
}

}  // namespace seampath::geom
