// Candidate triangles of a view and their area weights (see visible_area.hpp).
#include "visible_area.hpp"

#include <algorithm>
#include <cmath>

#include "visible_parallel.hpp"

namespace seampath::cad::detail {

namespace {
constexpr double kDegenerateSine = 1e-12;  // as geom::compute_face_normals
}

AreaSampler::AreaSampler(const geom::TriangleMesh& mesh, const ViewGeometry& view,
                         const std::optional<geom::Vec3>& second, unsigned threads)
    : mesh_(mesh), view_(view), second_(second) {
  // Outcodes once per vertex: each vertex serves about six triangles.
  outcode_.resize(view.perspective ? mesh.vertices.size() : 0);
  parallel_tiles(outcode_.size(), 16 * kTile, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) outcode_[v] = frustum_outcode(view, mesh.vertices[v]);
  });
  std::vector<double> totals((mesh.triangles.size() + kTile - 1) / kTile);
  parallel_tiles(totals.size(), 16, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<double> buffer(kTile);
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t n = tile_cumulative(k, buffer.data());
      totals[k] = n ? buffer[n - 1] : 0;
    }
  });
  tile_end_.resize(totals.size());
  double sum = 0;
  for (std::size_t k = 0; k < totals.size(); ++k) tile_end_[k] = sum += totals[k];
}

// A triangle can hold a visible point only if it is not degenerate, faces every centre (a plane
// faces a point as a whole) and is not wholly outside one frustum plane (its three corners share
// an outcode bit). All three tests are exact: the cull changes the cost, not the distribution.
double AreaSampler::weight(std::size_t t) const {
  const auto& idx = mesh_.triangles[t];
  const auto i0 = static_cast<std::size_t>(idx[0]), i1 = static_cast<std::size_t>(idx[1]),
             i2 = static_cast<std::size_t>(idx[2]);
  if (view_.perspective && (outcode_[i0] & outcode_[i1] & outcode_[i2])) return 0;
  const geom::Vec3& a = mesh_.vertices[i0];
  const geom::Vec3 e1 = mesh_.vertices[i1] - a, e2 = mesh_.vertices[i2] - a, cross = e1.cross(e2);  // 2·area
  const double len2 = cross.squaredNorm();
  if (!(len2 > kDegenerateSine * kDegenerateSine * e1.squaredNorm() * e2.squaredNorm()) || !std::isfinite(len2))
    return 0;
  if (view_.perspective ? !(cross.dot(view_.origin - a) > 0) : !(cross.dot(view_.direction()) < 0)) return 0;
  if (second_ && !(cross.dot(*second_ - a) > 0)) return 0;
  return 0.5 * std::sqrt(len2);
}

std::size_t AreaSampler::tile_of(double x) const {
  const auto k = static_cast<std::size_t>(std::upper_bound(tile_end_.begin(), tile_end_.end(), x) - tile_end_.begin());
  if (k < tile_end_.size()) return k;
  // x rounded up to total(): the last tile with any weight.
  std::size_t last = tile_end_.size() - 1;
  while (last > 0 && tile_end_[last] == tile_end_[last - 1]) --last;
  return last;
}

std::size_t AreaSampler::tile_cumulative(std::size_t tile, double* cum) const {
  const std::size_t begin = tile * kTile, end = std::min(mesh_.triangles.size(), begin + kTile);
  double sum = 0;
  for (std::size_t t = begin; t < end; ++t) cum[t - begin] = sum += weight(t);
  return end - begin;
}

std::uint32_t AreaSampler::pick(std::size_t tile, const double* cum, std::size_t count, double local) const {
  auto j = static_cast<std::size_t>(std::upper_bound(cum, cum + count, local) - cum);
  if (j == count) j = count - 1;               // local rounded up to the tile's total
  while (j > 0 && cum[j] == cum[j - 1]) --j;   // never a zero-weight triangle
  return static_cast<std::uint32_t>(tile * kTile + j);
}

}  // namespace seampath::cad::detail
