#pragma once
// Closed triangle meshes of simple solids, for test scenes, the simulator and sample workpieces.
#include "seampath/geometry/types.hpp"

namespace seampath::geom {

// The axis-aligned box [min, max]: 8 vertices, 12 triangles, counter-clockwise seen from outside
// (outward face normals).
TriangleMesh box_mesh(const Vec3& min, const Vec3& max);

// a ∪ b as one mesh (b's indices shifted); normals kept.
TriangleMesh merged(TriangleMesh a, const TriangleMesh& b);

}  // namespace seampath::geom
