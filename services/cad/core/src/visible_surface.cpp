// Paper §5 (eq. 11): the visible CAD surface as area-uniform samples, each checked by exact rays.
// The approach and its reasons are in visible_surface.hpp.
#include "seampath/cad/visible_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>

#include "visible_area.hpp"
#include "visible_parallel.hpp"
#include "visible_view.hpp"

namespace seampath::cad {

namespace {

using detail::AreaSampler;
using detail::ViewGeometry;
using geom::Vec3;

constexpr std::size_t kPilot = 1024;        // fewest candidates drawn (for the area estimate)
constexpr std::size_t kMaxBatch = 1 << 18;  // bounds the memory of one batch
constexpr double kBudgetFactor = 50;        // candidates drawn ≤ 50 × the count's upper bound
// A ray towards a sample stops 1e-6 of its length short of it, plus Embree's float rounding
// (~1e-7 of the coordinates, divided by the cosine of incidence, which we floor at 0.01).
constexpr double kRelativeGap = 1e-6;
constexpr double kFloatGap = 4e-7;
constexpr double kMinCos = 1e-2;

struct Draw {  // the random numbers of one candidate, drawn in order from the seed
  double x, sqrt_r1, r2;
};
struct Candidate {
  Vec3 p;
  std::uint32_t triangle = 0;
  bool visible = false;
};

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Vec3 unit_normal(const geom::TriangleMesh& mesh, std::uint32_t t, Vec3* a = nullptr, Vec3* b = nullptr,
                 Vec3* c = nullptr) {
  const auto& tri = mesh.triangles[t];
  const Vec3& va = mesh.vertices[static_cast<std::size_t>(tri[0])];
  const Vec3& vb = mesh.vertices[static_cast<std::size_t>(tri[1])];
  const Vec3& vc = mesh.vertices[static_cast<std::size_t>(tri[2])];
  if (a) *a = va, *b = vb, *c = vc;
  return (vb - va).cross(vc - va).normalized();
}

// Nothing on the open segment from `from` to p, short of p by the gap explained above.
bool sees(const raycast::RayScene& scene, const ViewGeometry& view, const Vec3& from, const Vec3& p, const Vec3& n) {
  const Vec3 d = p - from;
  const double len = d.norm();
  const double cos = std::max(std::abs(n.dot(d)) / len, kMinCos);
  const double gap = kRelativeGap * len + kFloatGap * view.float_scale_mm / cos;
  return gap < len && !scene.occluded(raycast::Ray{from, d}, 0, 1 - gap / len);
}

// Seen by one view: its centre and, where given, its second centre. Facing them is settled by the
// cull (AreaSampler::keeps) before this is asked.
bool facing(const detail::ResolvedView& rv, const Vec3& from, const Vec3& p, const Vec3& n) {
  return rv.min_cos < 0 || n.dot((from - p).normalized()) >= rv.min_cos;
}

bool seen_by(const raycast::RayScene& scene, const detail::ResolvedView& rv, const Vec3& p, const Vec3& n) {
  const ViewGeometry& view = rv.geometry;
  if (rv.second && !facing(rv, *rv.second, p, n)) return false;
  if (view.perspective) {
    if (!facing(rv, view.origin, p, n)) return false;
    if (!detail::in_view(view, p) || !sees(scene, view, view.origin, p, n)) return false;
  } else {  // backwards from the point, against the viewing direction, out of the box
    const Vec3 back = -view.direction();
    if (rv.min_cos >= 0 && n.dot(back) < rv.min_cos) return false;
    const double gap = kRelativeGap * view.diagonal_mm + kFloatGap * view.float_scale_mm / std::max(std::abs(n.dot(back)), kMinCos);
    if (scene.occluded(raycast::Ray{p, back}, gap, std::numeric_limits<double>::infinity())) return false;
  }
  return !rv.second || sees(scene, view, *rv.second, p, n);
}

// Visible if any view whose cull keeps its triangle sees it (the union). Each candidate is drawn
// and tested once, so where views overlap a point still counts once.
bool visible(const AreaSampler& sampler, const raycast::RayScene& scene, std::span<const detail::ResolvedView> views,
             std::uint32_t triangle, const Vec3& p, const Vec3& n) {
  if (views.size() == 1) return seen_by(scene, views[0], p, n);  // a candidate: the one view keeps it
  for (std::size_t k = 0; k < views.size(); ++k)
    if (sampler.keeps(k, triangle) && seen_by(scene, views[k], p, n)) return true;
  return false;
}

// Turns a batch of draws into tested candidates: draws are grouped by tile (counting sort), each
// tile with draws is re-weighed once, and its draws are resolved and ray-tested in parallel.
// The result depends only on the draws, never on the thread count.
void resolve(const AreaSampler& sampler, const raycast::RayScene& scene, const geom::TriangleMesh& mesh,
             std::span<const detail::ResolvedView> views, unsigned threads, const std::vector<Draw>& draws,
             std::vector<Candidate>& out) {
  std::vector<std::uint32_t> tile(draws.size()), start(sampler.tiles() + 1, 0), order(draws.size());
  for (std::size_t i = 0; i < draws.size(); ++i) ++start[(tile[i] = static_cast<std::uint32_t>(sampler.tile_of(draws[i].x))) + 1];
  for (std::size_t k = 0; k < sampler.tiles(); ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), busy;
  for (std::size_t i = 0; i < draws.size(); ++i) order[fill[tile[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k < sampler.tiles(); ++k)
    if (start[k + 1] > start[k]) busy.push_back(static_cast<std::uint32_t>(k));
  out.assign(draws.size(), {});
  detail::parallel_tiles(busy.size(), 4, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<double> cum(AreaSampler::kTile);
    for (std::size_t g = begin; g < end; ++g) {
      const std::size_t k = busy[g], count = sampler.tile_cumulative(k, cum.data());
      for (std::uint32_t o = start[k]; o < start[k + 1]; ++o) {
        const Draw& d = draws[order[o]];
        Candidate& c = out[order[o]];
        c.triangle = sampler.pick(k, cum.data(), count, d.x - sampler.tile_start(k));
        Vec3 a, b, e;
        const Vec3 n = unit_normal(mesh, c.triangle, &a, &b, &e);
        c.p = (1 - d.sqrt_r1) * a + d.sqrt_r1 * (1 - d.r2) * b + d.sqrt_r1 * d.r2 * e;  // uniform (sqrt trick)
        c.visible = visible(sampler, scene, views, c.triangle, c.p, n);
      }
    }
  });
}

tl::unexpected<VisibilityError> fail(VisibilityErrorCode code, const char* what) {
  return tl::unexpected(VisibilityError{code, what});
}

}  // namespace

tl::expected<VisibleSurface, VisibilityError> sample_visible_surface(const raycast::RayScene& scene,
                                                                      const geom::TriangleMesh& mesh,
                                                                      const VisibilityOptions& options) {
  if (scene.triangle_count() != mesh.triangles.size())  // a caller's bug, not a request's
    throw std::invalid_argument("sample_visible_surface: the scene was not built from this mesh");
  const auto views = detail::resolve_views(options, scene.bounds());  // = mesh.bbox(), computed once
  if (!views) return tl::unexpected(views.error());
  if (!(options.density_per_mm2 >= 0) || !std::isfinite(options.density_per_mm2))
    return fail(VisibilityErrorCode::invalid_options, "density_per_mm2 must be finite and >= 0");

  const AreaSampler sampler(mesh, *views, options.threads);
  const double area = sampler.total();
  if (!(area > 0)) return fail(VisibilityErrorCode::nothing_visible, "no triangle faces a view inside its frustum");

  // The count's upper bound (every candidate visible); the real target follows the acceptance rate.
  // Counts are computed in double and clamped below 2^60, so no conversion can overflow.
  const double density = options.density_per_mm2, max_points = std::min(static_cast<double>(options.max_points), 0x1p60);
  const auto cap = static_cast<std::size_t>(density > 0 ? std::min(max_points, std::ceil(density * area)) : max_points);
  const std::size_t budget =
      std::max(kPilot, static_cast<std::size_t>(std::min(kBudgetFactor * static_cast<double>(cap), 0x1p60)));
  std::mt19937_64 rng(options.seed);
  std::vector<Draw> draws;
  std::vector<Candidate> batch, kept;
  std::size_t drawn = 0, target = cap, want = std::min(budget, std::max(kPilot, cap));
  while (want > 0) {
    draws.resize(std::min(want, kMaxBatch));
    for (auto& d : draws) {  // sequential: the same seed, the same points
      d.x = uniform01(rng) * area;
      d.sqrt_r1 = std::sqrt(uniform01(rng));
      d.r2 = uniform01(rng);
    }
    resolve(sampler, scene, mesh, *views, options.threads, draws, batch);
    for (const auto& c : batch)
      if (c.visible) kept.push_back(c);
    drawn += draws.size();
    const double rate = static_cast<double>(kept.size()) / static_cast<double>(drawn);
    if (density > 0)
      target = static_cast<std::size_t>(std::min(static_cast<double>(cap), std::round(density * area * rate)));
    if (kept.size() >= target || drawn >= budget) break;
    // Enough for the rest at the observed rate, +10 %; with nothing accepted yet, all that is left.
    const double expect = kept.empty() ? 0 : static_cast<double>(target - kept.size()) / rate * 1.1;
    want = std::min(budget - drawn, kept.empty() ? budget : std::max(kPilot, static_cast<std::size_t>(expect)));
  }
  if (kept.empty()) return fail(VisibilityErrorCode::nothing_visible, "no sampled point is visible from the view");

  VisibleSurface out;
  if (options.want_depth_image) out.depth = detail::render_depth(scene, mesh, views->front().geometry, options.threads);
  out.visible_area_mm2 = area * static_cast<double>(kept.size()) / static_cast<double>(drawn);
  kept.resize(std::min(kept.size(), target));  // candidates are i.i.d.: the first `target` are unbiased
  out.samples.points.reserve(kept.size());
  out.samples.normals.reserve(kept.size());
  out.triangles.reserve(kept.size());
  for (const auto& c : kept) {
    out.samples.points.push_back(c.p);
    out.samples.normals.push_back(unit_normal(mesh, c.triangle));
    out.triangles.push_back(c.triangle);
  }
  return out;
}

}  // namespace seampath::cad
