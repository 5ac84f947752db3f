#pragma once
// Private: the scene's double-precision triangle records, and the closest-point query over them.
#include <embree3/rtcore.h>

#include <optional>

#include "seampath/raycast/ray_scene.hpp"

namespace seampath::raycast::detail {

// Double-precision copy of one triangle, laid out for the hit refinement: one random access (two
// adjacent cache lines) per hit instead of an index load plus three vertex loads. Plain doubles
// so that it can live in raw (huge-page) memory.
struct Triangle {
  double a[3], e1[3], e2[3];  // corner v0 and the edges v1 − v0, v2 − v0
};

// Embree's point query over `scene`, whose primitive i is triangles[i].
std::optional<ClosestPoint> closest_point(RTCScene scene, const Triangle* triangles, const geom::Vec3& p,
                                          double radius);

}  // namespace seampath::raycast::detail
