#pragma once
// The scanned mesh of an organised cloud (issue 4: ingesting a cloud gives the same outputs as
// decoding, the mesh included). The triangles follow the stripe decoder's grid_mesh rule, which
// both share (grid_triangles.hpp), so that a depth step is left open the same way in either.
#include <cstdint>
#include <vector>

#include "seampath/cloud/organised_grid.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::scan {

// Largest depth difference between the corners of a scanned-mesh triangle, by default.
inline constexpr double kDefaultMaxDepthJumpMm = 2.0;

// The cloud's points as vertices, index for index (so the mesh lies exactly on the cloud in any
// frame), two triangles per 2×2 cell of the grid, none with a missing corner or with two corners
// whose distance from `viewpoint` (the sensor; the decoder's depth d = Dp − x is the same rule
// seen along its axis) differs by more than max_jump_mm. One winding for the whole mesh, the one
// most faces agree with the cloud's normals on (with the direction to the viewpoint where it has
// none): the grid's handedness is the same everywhere, so a per-face choice could only differ at
// folds, where it would break the mesh's consistent orientation.
geom::TriangleMesh organised_mesh(const geom::PointCloud& cloud, const cloud::OrganisedGrid& grid,
                                  double max_jump_mm = kDefaultMaxDepthJumpMm,
                                  const geom::Vec3& viewpoint = geom::Vec3::Zero());

}  // namespace seampath::scan
