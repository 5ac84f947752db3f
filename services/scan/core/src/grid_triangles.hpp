#pragma once
// Internal to the scan core: the one triangulation of an organised grid, shared by the stripe
// decoder's mesh (stripe × column) and an organised cloud's mesh (row × column).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace seampath::scan::detail {

// Two triangles per 2×2 cell of a row-major grid of point indices (−1: no point),
// (r, c) (r, c+1) (r+1, c) and (r, c+1) (r+1, c+1) (r+1, c). A triangle is left out where a
// corner is missing or two of its corners differ in depth[i] by more than max_jump_mm: between
// grid neighbours such a jump is an occlusion edge or a step, not surface, and a bridge would
// invent a wall that the registration then matches against.
std::vector<Eigen::Vector3i> grid_triangles(int rows, int cols, std::span<const std::int32_t> cells,
                                            std::span<const double> depth, double max_jump_mm);

}  // namespace seampath::scan::detail
