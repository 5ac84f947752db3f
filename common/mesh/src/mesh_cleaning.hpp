#pragma once
// Private to mesh loading: turns a raw indexed mesh (possibly a triangle soup) into the clean,
// welded mesh the rest of the CAD core relies on. No assimp here, so it is testable on its own.
#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::mesh::detail {

// Precondition: every coordinate is finite and every index is in range (the importer checks).
// Welds vertices with bit-identical positions (+0 and -0 equal), drops degenerate triangles
// (a repeated vertex after welding, area < 1e-12 * bbox_diagonal^2, or no computable normal),
// removes vertices no triangle uses, computes unit face normals, and fills report.vertices,
// .triangles, .dropped_triangles, .boundary_edges and .non_manifold_edges.
geom::TriangleMesh clean_mesh(geom::TriangleMesh raw, MeshReport& report);

}  // namespace seampath::mesh::detail
