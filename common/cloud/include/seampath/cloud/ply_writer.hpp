#pragma once
// Binary little-endian PLY for point clouds and meshes (DESIGN.md §1: bulk data travels as
// binary files). The reader of clouds is cloud_io.hpp; meshes are read by seampath_mesh.
#include <cstdint>
#include <span>
#include <string>
#include <variant>

#include "seampath/geometry/types.hpp"

namespace seampath::cloud {

// x y z (and nx ny nz when the cloud has normals) as float32, millimetres.
std::string encode_ply(const geom::PointCloud& cloud);
// One extra per-vertex scalar property: `property int <name>` or `property float <name>`,
// one value per point (e.g. the decoder's stripe index and pixel).
struct PlyScalarColumn {
  std::string name;
  std::variant<std::span<const std::int32_t>, std::span<const float>> values;
};
// As above, then the columns in order after the coordinates (and normals). Throws
// std::invalid_argument when a column's length differs from the point count.
std::string encode_ply(const geom::PointCloud& cloud, std::span<const PlyScalarColumn> columns);
// Vertices (float32 x y z) and triangles (uchar count, int32 indices).
std::string encode_ply(const geom::TriangleMesh& mesh);
// The same with a normal per vertex (float32 nx ny nz after x y z), or none when empty: a
// stripe scan's mesh carries its points' grid normals, which picking on its points needs (its
// triangles' normals span faces across a kink). Throws std::invalid_argument on a count mismatch.
std::string encode_ply(const geom::TriangleMesh& mesh, std::span<const geom::Vec3> vertex_normals);

}  // namespace seampath::cloud
