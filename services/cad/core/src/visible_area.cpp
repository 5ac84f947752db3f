// Candidate triangles of a view and their area weights (see visible_area.hpp).
#include "visible_area.hpp"

#include <algorithm>
#include <cmath>

#include "visible_parallel.hpp"

namespace seampath::cad::detail {

namespace {
constexpr double kDegenerateSine = 1e-12;  // as geom::compute_face_normals
}

AreaSampler::AreaSampler(const geom::TriangleMesh& mesh, std::span<const ResolvedView> views, unsigned threads)
    : mesh_(mesh), views_(views), outcode_(views.size()) {
  // Outcodes once per vertex and view: each vertex serves about six triangles.
  for (std::size_t k = 0; k < views.size(); ++k) {
    const ViewGeometry& view = views[k].geometry;
    auto& codes = outcode_[k];
    codes.resize(view.perspective ? mesh.vertices.size() : 0);
    parallel_tiles(codes.size(), 16 * kTile, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) codes[v] = frustum_outcode(view, mesh.vertices[v]);
    });
  }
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

// A triangle can hold a point visible from a view only if it is not degenerate, faces the view's
// centres (a plane faces a point as a whole) and is not wholly outside one of its frustum planes
// (its three corners share an outcode bit); it is a candidate if some view passes. All the tests
// are exact: the cull changes the cost, not the distribution.
double AreaSampler::weight(std::size_t t) const {
  const auto& idx = mesh_.triangles[t];
  const auto i0 = static_cast<std::size_t>(idx[0]), i1 = static_cast<std::size_t>(idx[1]),
             i2 = static_cast<std::size_t>(idx[2]);
  std::size_t first = 0;  // the first view whose frustum may hold part of it: the cheap test first
  while (first < views_.size() && outside(first, i0, i1, i2)) ++first;
  if (first == views_.size()) return 0;
  const geom::Vec3& a = mesh_.vertices[i0];
  const geom::Vec3 e1 = mesh_.vertices[i1] - a, e2 = mesh_.vertices[i2] - a, cross = e1.cross(e2);  // 2·area
  const double len2 = cross.squaredNorm();
  if (!(len2 > kDegenerateSine * kDegenerateSine * e1.squaredNorm() * e2.squaredNorm()) || !std::isfinite(len2))
    return 0;
  for (std::size_t k = first; k < views_.size(); ++k)
    if ((k == first || !outside(k, i0, i1, i2)) && faces(k, a, cross)) return 0.5 * std::sqrt(len2);
  return 0;
}

bool AreaSampler::faces(std::size_t k, const geom::Vec3& a, const geom::Vec3& cross) const {
  const ViewGeometry& view = views_[k].geometry;
  const auto& second = views_[k].second;
  if (view.perspective ? !(cross.dot(view.origin - a) > 0) : !(cross.dot(view.direction()) < 0)) return false;
  return !second || cross.dot(*second - a) > 0;
}

bool AreaSampler::keeps(std::size_t k, std::size_t t) const {
  const auto& idx = mesh_.triangles[t];
  const auto i0 = static_cast<std::size_t>(idx[0]), i1 = static_cast<std::size_t>(idx[1]),
             i2 = static_cast<std::size_t>(idx[2]);
  if (outside(k, i0, i1, i2)) return false;
  const geom::Vec3& a = mesh_.vertices[i0];
  return faces(k, a, (mesh_.vertices[i1] - a).cross(mesh_.vertices[i2] - a));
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
