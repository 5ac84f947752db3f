#pragma once
// Private: the candidate triangles of a view, weighted by area, for area-uniform draws.
// No per-triangle table: only each tile's total is kept, and the triangles of a tile are
// re-weighed when draws land in it (visible_surface.cpp groups a batch's draws by tile). On a
// 1M-triangle mesh a 12 MB table cost more in first-touch page faults than a re-weighing pass.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "visible_view.hpp"

namespace seampath::cad::detail {

class AreaSampler {
 public:
  static constexpr std::size_t kTile = 1024;  // triangles per tile

  AreaSampler(const geom::TriangleMesh& mesh, const ViewGeometry& view, const std::optional<geom::Vec3>& second,
              unsigned threads);

  [[nodiscard]] double total() const { return tile_end_.empty() ? 0 : tile_end_.back(); }
  [[nodiscard]] std::size_t tiles() const { return tile_end_.size(); }
  // The tile whose cumulative-area interval holds x ∈ [0, total()), and where that interval starts.
  [[nodiscard]] std::size_t tile_of(double x) const;
  [[nodiscard]] double tile_start(std::size_t tile) const { return tile ? tile_end_[tile - 1] : 0.0; }
  // cum[j] = weight of the tile's first j + 1 triangles (exactly as summed for its total); returns
  // how many triangles the tile has. cum must hold kTile values.
  std::size_t tile_cumulative(std::size_t tile, double* cum) const;
  // The triangle of the tile whose interval holds `local` = x − tile_start (never a zero-weight one).
  [[nodiscard]] std::uint32_t pick(std::size_t tile, const double* cum, std::size_t count, double local) const;

 private:
  // Area if the triangle can hold a visible point, else 0 (see the .cpp).
  [[nodiscard]] double weight(std::size_t t) const;

  const geom::TriangleMesh& mesh_;
  const ViewGeometry& view_;
  std::optional<geom::Vec3> second_;
  std::vector<std::uint8_t> outcode_;  // per vertex, perspective only
  std::vector<double> tile_end_;       // cumulative weight at the end of each tile
};

}  // namespace seampath::cad::detail
