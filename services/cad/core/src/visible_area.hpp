#pragma once
// Private: the candidate triangles of one or more views (a triangle is a candidate if any view's
// cull keeps it, so each counts once however many views see it), weighted by area, for
// area-uniform draws over the union.
// No per-triangle table: only each tile's total is kept, and the triangles of a tile are
// re-weighed when draws land in it (visible_surface.cpp groups a batch's draws by tile). On a
// 1M-triangle mesh a 12 MB table cost more in first-touch page faults than a re-weighing pass.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "visible_view.hpp"

namespace seampath::cad::detail {

class AreaSampler {
 public:
  static constexpr std::size_t kTile = 1024;  // triangles per tile

  // `views` must outlive the sampler.
  AreaSampler(const geom::TriangleMesh& mesh, std::span<const ResolvedView> views, unsigned threads);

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
  // View k's cull keeps triangle t (the tests of weight() for that view alone): only such views
  // can see a point of it.
  [[nodiscard]] bool keeps(std::size_t k, std::size_t t) const;

 private:
  // Area if the triangle can hold a visible point, else 0 (see the .cpp).
  [[nodiscard]] double weight(std::size_t t) const;
  // The triangle's three corners share an outcode bit of view k: wholly outside one frustum plane.
  [[nodiscard]] bool outside(std::size_t k, std::size_t i0, std::size_t i1, std::size_t i2) const {
    const auto& o = outcode_[k];
    return !o.empty() && (o[i0] & o[i1] & o[i2]);
  }

  // The triangle (corner a, cross = 2·area·normal) faces view k's centre and second centre.
  [[nodiscard]] bool faces(std::size_t k, const geom::Vec3& a, const geom::Vec3& cross) const;

  const geom::TriangleMesh& mesh_;
  std::span<const ResolvedView> views_;
  // Per view, per vertex; empty for orthographic. One byte per vertex and perspective view: the
  // API's 64 views of a 2.5M-vertex mesh hold 160 MB while a request runs.
  std::vector<std::vector<std::uint8_t>> outcode_;
  std::vector<double> tile_end_;       // cumulative weight at the end of each tile
};

}  // namespace seampath::cad::detail
