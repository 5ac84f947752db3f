#pragma once
// Binary little-endian PLY for point clouds (DESIGN.md §1: bulk data travels as binary files).
#include <string>

#include "seampath/geometry/types.hpp"

namespace seampath::geom {

// x y z (and nx ny nz when the cloud has normals) as float32, millimetres.
std::string encode_ply(const PointCloud& cloud);
// Vertices (float32 x y z) and triangles (uchar count, int32 indices).
std::string encode_ply(const TriangleMesh& mesh);

}  // namespace seampath::geom
