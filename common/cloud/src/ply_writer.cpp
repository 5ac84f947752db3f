#include "seampath/cloud/ply_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace seampath::cloud {
namespace {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof value);
}
void put_float(std::string& out, double value) { put(out, static_cast<float>(value)); }

std::size_t column_size(const PlyScalarColumn& c) {
  return std::visit([](auto values) { return values.size(); }, c.values);
}

}  // namespace

std::string encode_ply(const geom::PointCloud& cloud) { return encode_ply(cloud, {}); }

std::string encode_ply(const geom::PointCloud& cloud, std::span<const PlyScalarColumn> columns) {
  for (const PlyScalarColumn& c : columns) {
    if (column_size(c) != cloud.points.size()) throw std::invalid_argument("PLY column " + c.name + ": one value per point");
  }
  const bool normals = cloud.has_normals();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex ";
  out += std::to_string(cloud.points.size());
  out += "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  for (const PlyScalarColumn& c : columns) {
    out += std::holds_alternative<std::span<const std::int32_t>>(c.values) ? "property int " : "property float ";
    out += c.name + "\n";
  }
  out += "end_header\n";
  out.reserve(out.size() + cloud.points.size() * ((normals ? 24 : 12) + 4 * columns.size()));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_float(out, cloud.points[i][k]);
    if (normals) {
      for (int k = 0; k < 3; ++k) put_float(out, cloud.normals[i][k]);
    }
    for (const PlyScalarColumn& c : columns) std::visit([&](auto values) { put(out, values[i]); }, c.values);
  }
  return out;
}

std::string encode_ply(const geom::TriangleMesh& mesh) { return encode_ply(mesh, {}); }

std::string encode_ply(const geom::TriangleMesh& mesh, std::span<const geom::Vec3> vertex_normals) {
  if (!vertex_normals.empty() && vertex_normals.size() != mesh.vertices.size())
    throw std::invalid_argument("encode_ply: one normal per vertex, or none");
  const bool normals = !vertex_normals.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment seampath, units mm\nelement vertex ";
  out += std::to_string(mesh.vertices.size());
  out += "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "element face ";
  out += std::to_string(mesh.triangles.size());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) put_float(out, mesh.vertices[i][k]);
    if (normals)
      for (int k = 0; k < 3; ++k) put_float(out, vertex_normals[i][k]);
  }
  for (const auto& t : mesh.triangles) {
    out.push_back(static_cast<char>(3));
    for (int k = 0; k < 3; ++k) {
      put(out, static_cast<std::int32_t>(t[k]));
    }
  }
  return out;
}

}  // namespace seampath::cloud
