// The depth image of a view (visible_surface.hpp): one ray per pixel centre, first hit exact.
//
// Primary rays are coherent, so they go to Embree as 4×4-pixel packets with the COHERENT flag
// (RayScene::intersect_coherent): about half the time of RayScene::intersect_into on the
// 1M-triangle bench. Embree picks the triangle in float; t is then recomputed in double against
// that triangle, as RayScene does.
#include <array>
#include <cmath>
#include <limits>
#include <span>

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

DepthImage render_depth(const raycast::RayScene& scene, const geom::TriangleMesh& mesh, const ViewGeometry& view,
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
  const std::size_t blocks_w = (w + kSide - 1) / kSide, blocks = blocks_w * ((h + kSide - 1) / kSide);

  parallel_tiles(blocks, blocks_w, threads, [&](std::size_t begin, std::size_t end) {
    std::array<raycast::Ray, kSide * kSide> rays;
    std::array<raycast::PacketHit, kSide * kSide> hits;
    std::array<std::size_t, kSide * kSide> pixel;
    for (std::size_t b = begin; b < end; ++b) {
      std::size_t n = 0;  // the block's pixels inside the image
      for (int k = 0; k < kSide * kSide; ++k) {
        const std::size_t c = (b % blocks_w) * kSide + k % kSide, r = (b / blocks_w) * kSide + k / kSide;
        if (c >= w || r >= h) continue;
        pixel[n] = r * w + c;
        const double cd = static_cast<double>(c), rd = static_cast<double>(r);
        if (view.perspective) {  // camera-frame direction ((c − cx)/fx, (r − cy)/fy, 1): t is the z depth
          rays[n] = {view.origin, R * Vec3((cd - view.cx) / view.fx, (rd - view.cy) / view.fy, 1.0)};
        } else {
          rays[n] = {image.plane_origin + cd * image.pixel_right + rd * image.pixel_down - margin * R.col(2), R.col(2)};
        }
        ++n;
      }
      scene.intersect_coherent(std::span(rays).first(n), t_far, std::span(hits).first(n));
      for (std::size_t k = 0; k < n; ++k) {
        if (!hits[k].hit) continue;
        const double t = refined_t(mesh, hits[k].triangle, rays[k].origin, rays[k].direction, hits[k].t);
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
