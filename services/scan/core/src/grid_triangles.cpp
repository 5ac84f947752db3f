#include "grid_triangles.hpp"

#include <cmath>
#include <cstddef>

namespace seampath::scan::detail {

std::vector<Eigen::Vector3i> grid_triangles(int rows, int cols, std::span<const std::int32_t> cells,
                                            std::span<const double> depth, double max_jump_mm) {
  std::vector<Eigen::Vector3i> out;
  auto cell = [&](int r, int c) { return cells[std::size_t(r) * std::size_t(cols) + std::size_t(c)]; };
  auto jump = [&](int a, int b) { return std::abs(depth[std::size_t(a)] - depth[std::size_t(b)]) > max_jump_mm; };
  auto add = [&](int a, int b, int c) {
    if (a < 0 || b < 0 || c < 0 || jump(a, b) || jump(b, c) || jump(a, c)) return;
    out.emplace_back(a, b, c);
  };
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const int p00 = cell(r, c), p01 = cell(r, c + 1), p10 = cell(r + 1, c), p11 = cell(r + 1, c + 1);
      add(p00, p01, p10);
      add(p01, p11, p10);
    }
  }
  return out;
}

}  // namespace seampath::scan::detail
