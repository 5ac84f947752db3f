// Exact closest point on the mesh: Embree's point query walks the scene's BVH within the radius
// and calls back per triangle; the triangle test is Ericson's closest-point-on-triangle
// (Real-Time Collision Detection §5.1.5) in double, and the callback shrinks the query radius so
// that later BVH nodes are culled. The k nearest vertices' triangles would be cheaper but wrong
// for long thin triangles; this is exact and still fast.
#include "closest_point.hpp"

#include <cmath>

namespace seampath::raycast::detail {
namespace {

using geom::Vec3;
using CVec3 = Eigen::Map<const Vec3>;

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& ab, const Vec3& ac) {
  const Vec3 b = a + ab, c = a + ac;
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct QueryState {
  const Triangle* triangles;
  Vec3 p;
  double best_d2;
  std::optional<ClosestPoint> best;
};

bool on_triangle(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<QueryState*>(args->userPtr);
  const Triangle& t = q->triangles[args->primID];
  const Vec3 c = closest_on_triangle(q->p, CVec3(t.a), CVec3(t.e1), CVec3(t.e2));
  const double d2 = (c - q->p).squaredNorm();
  if (d2 >= q->best_d2) return false;
  q->best_d2 = d2;
  q->best = ClosestPoint{c, args->primID, std::sqrt(d2)};
  // Float BVH: pad the radius by float rounding of the coordinates so no closer triangle is culled.
  args->query->radius = static_cast<float>(std::sqrt(d2) * (1 + 1e-6) + 1e-4);
  return true;
}

}  // namespace

std::optional<ClosestPoint> closest_point(RTCScene scene, const Triangle* triangles, const Vec3& p, double radius) {
  if (!p.allFinite() || !(radius > 0)) return std::nullopt;  // an infinite radius searches everything
  QueryState state{triangles, p, radius * radius, std::nullopt};
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0;
  query.radius = static_cast<float>(radius * (1 + 1e-6) + 1e-4);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene, &query, &context, on_triangle, &state);
  return state.best;
}

}  // namespace seampath::raycast::detail
