// The depth image of a view (visible_surface.hpp): one ray per pixel centre, first hit exact.
//
// Primary rays are coherent, so they go to Embree as 4×4-pixel packets (rtcIntersect16) with the
// COHERENT context flag, on the RayScene's own scene (RayScene::embree_scene). RayScene has no
// coherent-ray entry point: on the 1M-triangle bench one 1024² image took 57 ms this way against
// 115 ms through RayScene::intersect_into in the same 4×4 order (91 ms without the flag) and
// 227 ms one RayScene::intersect per pixel (one thread each). Embree picks the triangle in float;
// t is then recomputed in double against that triangle, as RayScene does.
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>

#include "visible_parallel.hpp"
#include "visible_view.hpp"

namespace seampath::cad::detail {

namespace {

using geom::Vec3;
constexpr int kSide = 4;  // packet = kSide × kSide pixels

// Ray–plane distance of the hit triangle in double (Embree already decided the ray hits it).
double refined_t(const geom::TriangleMesh& mesh, unsigned triangle, const Vec3& o, const Vec3& d, float t_float) {
  const auto& tri = mesh.triangles[triangle];
  const Vec3& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
  const Vec3 n = (mesh.vertices[static_cast<std::size_t>(tri[1])] - a).cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - a);
  const double den = n.dot(d);
  const double t = n.dot(a - o) / den;
  return den != 0 && std::isfinite(t) ? t : static_cast<double>(t_float);
}

}  // namespace

DepthImage render_depth(const RayScene& scene, const geom::TriangleMesh& mesh, const ViewGeometry& view,
                        unsigned threads) {
  DepthImage image;
  image.width = view.width;
  image.height = view.height;
  const auto w = static_cast<std::size_t>(view.width), h = static_cast<std::size_t>(view.height);
  image.depth_mm.assign(w * h, std::numeric_limits<float>::infinity());
  const Eigen::Matrix3d& R = view.R_base_cam;
  // Orthographic rays start a little in front of the plane, so a face lying in it is still hit.
  const double margin = 1e-2 * view.diagonal_mm + 1e-3;
  if (!view.perspective) {
    image.plane_origin = view.origin + R.col(0) * view.c0 + R.col(1) * view.r0;
    image.pixel_right = R.col(0) * view.step_c;
    image.pixel_down = R.col(1) * view.step_r;
  }
  const float t_far = view.perspective && view.far_mm < 1e30 ? static_cast<float>(view.far_mm)
                                                             : std::numeric_limits<float>::infinity();
  auto* rtc_scene = static_cast<RTCScene>(scene.embree_scene());
  const std::size_t blocks_w = (w + kSide - 1) / kSide, blocks = blocks_w * ((h + kSide - 1) / kSide);

  parallel_tiles(blocks, blocks_w, threads, [&](std::size_t begin, std::size_t end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    Vec3 origin[16], direction[16];
    std::size_t pixel[16];
    for (std::size_t b = begin; b < end; ++b) {
      for (int k = 0; k < 16; ++k) {
        const std::size_t c = (b % blocks_w) * kSide + k % kSide, r = (b / blocks_w) * kSide + k / kSide;
        valid[k] = c < w && r < h ? -1 : 0;
        pixel[k] = r * w + c;
        const double cd = static_cast<double>(c), rd = static_cast<double>(r);
        if (view.perspective) {  // camera-frame direction ((c − cx)/fx, (r − cy)/fy, 1): t is the z depth
          origin[k] = view.origin;
          direction[k] = R * Vec3((cd - view.cx) / view.fx, (rd - view.cy) / view.fy, 1.0);
        } else {
          origin[k] = image.plane_origin + cd * image.pixel_right + rd * image.pixel_down - margin * R.col(2);
          direction[k] = R.col(2);
        }
        rh.ray.org_x[k] = static_cast<float>(origin[k].x());
        rh.ray.org_y[k] = static_cast<float>(origin[k].y());
        rh.ray.org_z[k] = static_cast<float>(origin[k].z());
        rh.ray.dir_x[k] = static_cast<float>(direction[k].x());
        rh.ray.dir_y[k] = static_cast<float>(direction[k].y());
        rh.ray.dir_z[k] = static_cast<float>(direction[k].z());
        rh.ray.tnear[k] = 0;
        rh.ray.tfar[k] = t_far;
        rh.ray.time[k] = 0;
        rh.ray.mask[k] = 0xFFFFFFFFu;
        rh.ray.id[k] = 0;
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, rtc_scene, &context, &rh);
      for (int k = 0; k < 16; ++k) {
        if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        const double t = refined_t(mesh, rh.hit.primID[k], origin[k], direction[k], rh.ray.tfar[k]);
        if (view.perspective) {  // a surface in front of near still hides what lies behind it
          if (t >= view.near_mm && t <= view.far_mm) image.depth_mm[pixel[k]] = static_cast<float>(t);
        } else {
          image.depth_mm[pixel[k]] = static_cast<float>(std::max(0.0, t - margin));
        }
      }
    }
  });
  return image;
}

}  // namespace seampath::cad::detail
