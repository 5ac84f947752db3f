#include "raw_embree.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

// The same chunking as RayScene/pick, so that thread counts compare like with like.
#include "seampath/raycast/ray_batches.hpp"

namespace bench {

using seampath::raycast::parallel_ray_chunks;

std::vector<RTCRay> to_rtc_rays(std::span<const seampath::raycast::Ray> rays) {
  std::vector<RTCRay> out(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    RTCRay& r = out[i];
    r = RTCRay{};
    r.org_x = static_cast<float>(rays[i].origin.x());
    r.org_y = static_cast<float>(rays[i].origin.y());
    r.org_z = static_cast<float>(rays[i].origin.z());
    r.dir_x = static_cast<float>(rays[i].direction.x());
    r.dir_y = static_cast<float>(rays[i].direction.y());
    r.dir_z = static_cast<float>(rays[i].direction.z());
    r.tnear = 0;
    r.tfar = std::numeric_limits<float>::infinity();
    r.mask = 0xFFFFFFFFu;
  }
  return out;
}

std::vector<std::uint32_t> raw_intersect1(RTCScene scene, const std::vector<RTCRay>& rays, unsigned threads) {
  std::vector<std::uint32_t> ids(rays.size());
  parallel_ray_chunks(rays.size(), threads, [&](std::size_t begin, std::size_t end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = begin; i < end; ++i) {
      RTCRayHit rh;
      rh.ray = rays[i];
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      ids[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kMiss : rh.hit.primID;
    }
  });
  return ids;
}

std::vector<std::uint32_t> raw_intersect16(RTCScene scene, const std::vector<RTCRay>& rays, unsigned threads) {
  std::vector<std::uint32_t> ids(rays.size());
  parallel_ray_chunks(rays.size(), threads, [&](std::size_t begin, std::size_t end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t first = begin; first < end; first += 16) {
      RTCRayHit16 p;  // SoA packet; declared 64-byte aligned by Embree
      alignas(64) int valid[16];  // Embree requires the mask aligned like the packet
      for (int k = 0; k < 16; ++k) {
        const std::size_t i = first + k;
        valid[k] = i < end ? -1 : 0;
        const RTCRay& r = rays[i < end ? i : begin];
        p.ray.org_x[k] = r.org_x, p.ray.org_y[k] = r.org_y, p.ray.org_z[k] = r.org_z;
        p.ray.dir_x[k] = r.dir_x, p.ray.dir_y[k] = r.dir_y, p.ray.dir_z[k] = r.dir_z;
        p.ray.tnear[k] = r.tnear, p.ray.tfar[k] = r.tfar, p.ray.time[k] = 0;
        p.ray.mask[k] = r.mask, p.ray.id[k] = 0, p.ray.flags[k] = 0;
        p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene, &context, &p);
      for (int k = 0; k < 16 && first + k < end; ++k)
        ids[first + k] = p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? kMiss : p.hit.primID[k];
    }
  });
  return ids;
}

RTCScene build_scene(const seampath::geom::TriangleMesh& mesh, RTCSceneFlags flags, RTCBuildQuality quality) {
  static RTCDevice device = rtcNewDevice(nullptr);
  if (!device) throw std::runtime_error("rtcNewDevice failed");
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, flags);
  rtcSetSceneBuildQuality(scene, quality);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, quality);  // as RayScene does
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("bench scene build failed");
  return scene;
}

std::vector<std::uint32_t> open3d_recipe(RTCScene scene, std::span<const float> rays6, unsigned threads) {
  constexpr std::size_t kBatch = 1024;  // Open3D's BATCH_SIZE
  const std::size_t n = rays6.size() / 6;
  std::vector<float> t_hit(n), uvs(2 * n), normals(3 * n);
  std::vector<std::uint32_t> geometry_ids(n), primitive_ids(n);
  parallel_ray_chunks(n, threads, [&](std::size_t begin, std::size_t end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t first = begin; first < end; first += kBatch) {
      const std::size_t m = std::min(kBatch, end - first);
      std::vector<RTCRayHit> rh(m);
      for (std::size_t i = 0; i < m; ++i) {
        const float* r = &rays6[6 * (first + i)];
        rh[i].ray = RTCRay{r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, std::numeric_limits<float>::infinity(),
                           0xFFFFFFFFu, static_cast<unsigned>(i), 0};
        rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect1M(scene, &context, rh.data(), static_cast<unsigned>(m), sizeof(RTCRayHit));
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t k = first + rh[i].ray.id;
        const RTCHit& h = rh[i].hit;
        const bool hit = h.geomID != RTC_INVALID_GEOMETRY_ID;
        t_hit[k] = rh[i].ray.tfar;
        geometry_ids[k] = h.geomID;
        primitive_ids[k] = hit ? h.primID : kMiss;
        uvs[2 * k] = hit ? h.u : 0, uvs[2 * k + 1] = hit ? h.v : 0;
        const float inv = hit ? 1.f / std::sqrt(h.Ng_x * h.Ng_x + h.Ng_y * h.Ng_y + h.Ng_z * h.Ng_z) : 0.f;
        normals[3 * k] = h.Ng_x * inv, normals[3 * k + 1] = h.Ng_y * inv, normals[3 * k + 2] = h.Ng_z * inv;
      }
    }
  });
  return primitive_ids;
}

}  // namespace bench
