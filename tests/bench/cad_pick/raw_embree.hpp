#pragma once
// The baselines of bench_cad_pick written straight against Embree: the speed limit for
// seampath::cad::pick on a scene built as RayScene builds its own, and the packet / non-robust variants it was chosen over.
#include <embree3/rtcore.h>

#include <cstdint>
#include <span>
#include <vector>

#include "seampath/raycast/ray_scene.hpp"

namespace bench {

inline constexpr std::uint32_t kMiss = RTC_INVALID_GEOMETRY_ID;

// Rays converted to float once, outside the timed loops (the limit does no conversion).
std::vector<RTCRay> to_rtc_rays(std::span<const seampath::raycast::Ray> rays);

// Triangle id of the first hit of every ray, kMiss for none.
std::vector<std::uint32_t> raw_intersect1(RTCScene scene, const std::vector<RTCRay>& rays, unsigned threads);
std::vector<std::uint32_t> raw_intersect16(RTCScene scene, const std::vector<RTCRay>& rays, unsigned threads);

// The mesh as an Embree scene on a device of the bench's own: with RayScene's settings
// (RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_HIGH) for the raw limit, or without ROBUST to price
// that flag. Release with rtcReleaseScene.
RTCScene build_scene(const seampath::geom::TriangleMesh& mesh, RTCSceneFlags flags, RTCBuildQuality quality);

// Open3D 0.16's RaycastingScene::CastRays re-enacted on raw Embree with ray.mask = ~0 instead
// of its 0 (Debian's Embree is built with ray masks, so the real one never hits anything):
// batches of 1024 rays through rtcIntersect1M, all of its outputs (t, ids, uv, unit normal)
// written to freshly allocated arrays. Threads as elsewhere in this bench, not TBB.
std::vector<std::uint32_t> open3d_recipe(RTCScene scene, std::span<const float> rays6, unsigned threads);

}  // namespace bench
