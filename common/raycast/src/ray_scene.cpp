// RayScene: Embree 3 finds which triangle a ray hits first (single precision, the fast part);
// the hit is then refined in double precision against that triangle (Möller–Trumbore), so that
// t, u, v and the hit point are exact to double rounding for the triangle Embree chose.
#include "seampath/raycast/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

#include "closest_point.hpp"
#include "ray_device.hpp"
#include "ray_huge_array.hpp"
#include "seampath/raycast/ray_batches.hpp"

namespace seampath::raycast {
namespace {

using geom::Vec3;

float to_float_t(double t) {  // an out-of-range double → float conversion is undefined behaviour
  if (t >= static_cast<double>(FLT_MAX)) return std::numeric_limits<float>::infinity();
  if (t <= -static_cast<double>(FLT_MAX)) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(t);
}

RTCRay to_rtc(const Ray& ray, double t_min, double t_max) {
  RTCRay r{};
  r.org_x = static_cast<float>(ray.origin.x());
  r.org_y = static_cast<float>(ray.origin.y());
  r.org_z = static_cast<float>(ray.origin.z());
  r.dir_x = static_cast<float>(ray.direction.x());
  r.dir_y = static_cast<float>(ray.direction.y());
  r.dir_z = static_cast<float>(ray.direction.z());
  r.tnear = to_float_t(std::max(t_min, 0.0));
  r.tfar = to_float_t(t_max);
  r.mask = 0xFFFFFFFFu;  // matches every geometry whether or not Embree was built with ray masks
  return r;
}

using detail::Triangle;
using CVec3 = Eigen::Map<const Vec3>;

constexpr double kDegenerateSine = 1e-12;  // as geom::compute_face_normals

// Möller–Trumbore in double, without the inside test: Embree already decided that the ray hits
// this triangle, we only want t, u, v without float rounding. For a ray parallel to the
// triangle's plane t is undefined, and Embree's float answer is kept.
void refine(const Ray& ray, const Triangle& tri, RayHit& hit) {
  const CVec3 e1(tri.e1), e2(tri.e2);
  const Vec3 n = e1.cross(e2);
  // |n| > k·|e1|·|e2| compared squared: one square root per hit instead of three.
  const double n2 = n.squaredNorm();
  const bool degenerate = !(n2 > kDegenerateSine * kDegenerateSine * e1.squaredNorm() * e2.squaredNorm()) ||
                          !std::isfinite(n2);
  hit.normal = degenerate ? Vec3::Zero() : Vec3(n / std::sqrt(n2));
  const Vec3 p = ray.direction.cross(e2);
  const double det = e1.dot(p);
  if (det == 0 || !std::isfinite(det)) return;
  const double inv = 1.0 / det;
  const Vec3 s = ray.origin - CVec3(tri.a);
  const Vec3 q = s.cross(e1);
  const double t = e2.dot(q) * inv;
  if (!std::isfinite(t)) return;
  hit.t = t;
  hit.u = s.dot(p) * inv;
  hit.v = ray.direction.dot(q) * inv;
}

// Lane k of a 16-ray packet, as to_rtc fills a single ray.
void set_lane(RTCRayHit16& p, std::size_t k, const Ray& r, float tnear, float tfar) {
  p.ray.org_x[k] = float(r.origin.x()), p.ray.org_y[k] = float(r.origin.y()), p.ray.org_z[k] = float(r.origin.z());
  p.ray.dir_x[k] = float(r.direction.x()), p.ray.dir_y[k] = float(r.direction.y()), p.ray.dir_z[k] = float(r.direction.z());
  p.ray.tnear[k] = tnear, p.ray.tfar[k] = tfar, p.ray.time[k] = 0;
  p.ray.mask[k] = 0xFFFFFFFFu, p.ray.id[k] = 0, p.ray.flags[k] = 0;  // mask: see to_rtc
  p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
  p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

void prefetch(const Triangle& tri) {
  __builtin_prefetch(&tri);
  __builtin_prefetch(reinterpret_cast<const char*>(&tri) + sizeof(Triangle) - 1);
}

// Rays are traced in packets of 16 (rtcIntersect16), then the hit triangles' records are
// prefetched together, then refined. On a large mesh each record is a cache miss; issued as a
// burst of 16 they overlap. Measured in bench_cad_pick (1M triangles, random rays): this runs at
// ~0.9× raw rtcIntersect1, against ~0.75× with one rtcIntersect1 and one prefetch per ray.
constexpr std::size_t kBlock = 16;

}  // namespace

struct RayScene::Impl {
  RTCScene scene = nullptr;
  detail::HugePageArray<Triangle> triangles;  // the mesh passed in need not outlive the scene
  geom::Aabb bounds;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }

  // At most kBlock rays: one Embree packet.
  void intersect_block(const Ray* rays, std::size_t n, RayHit* out, double t_min, double t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit16 p;  // structure of arrays, 64-byte aligned by its declaration
    alignas(64) int valid[kBlock];  // Embree requires the mask aligned like the packet
    const float tnear = to_float_t(std::max(t_min, 0.0)), tfar = to_float_t(t_max);
    for (std::size_t k = 0; k < kBlock; ++k) {
      valid[k] = k < n ? -1 : 0;
      set_lane(p, k, rays[k < n ? k : 0], tnear, tfar);  // idle lanes get a copy of a real ray: no NaNs in flight
    }
    rtcIntersect16(valid, scene, &context, &p);
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = RayHit{};
      if (p.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      out[i] = RayHit{true, p.ray.tfar[i], p.hit.primID[i], p.hit.u[i], p.hit.v[i], Vec3::Zero()};  // kept if refine fails
      prefetch(triangles[p.hit.primID[i]]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (out[i].hit) refine(rays[i], triangles[out[i].triangle], out[i]);
  }

  // A lone ray (a click) goes through rtcIntersect1: a 16-wide packet with one live lane is
  // slower. A loop of single calls runs at ~0.67× raw rtcIntersect1 (0.6× with the packet),
  // since its record miss cannot overlap with anything: batch callers should pass spans.
  void intersect_one(const Ray& ray, RayHit& out, double t_min, double t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray = to_rtc(ray, t_min, t_max);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    out = RayHit{};
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
    out = RayHit{true, rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v, Vec3::Zero()};
    refine(ray, triangles[rh.hit.primID], out);
  }

  void intersect_all(std::span<const Ray> rays, std::span<RayHit> out, double t_min, double t_max) const {
    if (!(std::max(t_min, 0.0) <= t_max)) {  // Embree requires tnear <= tfar
      std::fill(out.begin(), out.end(), RayHit{});
      return;
    }
    if (rays.size() == 1) return intersect_one(rays[0], out[0], t_min, t_max);
    for (std::size_t b = 0; b < rays.size(); b += kBlock)
      intersect_block(rays.data() + b, std::min(kBlock, rays.size() - b), out.data() + b, t_min, t_max);
  }
};

RayScene::RayScene(const geom::TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  // Embree reads indices unchecked; an out-of-range one would read past the vertex buffer.
  if (const auto bad = geom::find_invalid_triangle(mesh))
    throw std::invalid_argument("RayScene: triangle " + std::to_string(*bad) + " has a vertex index out of range");
  const RTCDevice device = detail::shared_device();
  detail::clear_errors(device);
  impl_->bounds = mesh.bbox();
  impl_->triangles = detail::HugePageArray<Triangle>(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    const Vec3& a = mesh.vertices[t[0]];
    Eigen::Map<Vec3>(impl_->triangles[i].a) = a;
    Eigen::Map<Vec3>(impl_->triangles[i].e1) = mesh.vertices[t[1]] - a;
    Eigen::Map<Vec3>(impl_->triangles[i].e2) = mesh.vertices[t[2]] - a;
  }

  impl_->scene = rtcNewScene(device);
  detail::throw_if_error(device, "rtcNewScene");
  // ROBUST: watertight traversal, so a ray through a shared edge or vertex (a click on the
  // diagonal of a quad) never slips between the two triangles. HIGH: the scene is built once
  // and queried many times, so a better BVH is worth the longer build.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  if (!mesh.triangles.empty()) {  // Embree rejects zero-sized buffers; an empty scene just misses
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    detail::throw_if_error(device, "rtcNewGeometry");
    rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
    // Embree pads buffers it allocates itself (it reads vertices with 16-byte loads).
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    if (!v || !idx) {
      rtcReleaseGeometry(geometry);
      detail::throw_if_error(device, "rtcSetNewGeometryBuffer");
      throw std::runtime_error("RayScene: rtcSetNewGeometryBuffer returned no buffer");
    }
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);  // the scene keeps its own reference
    rtcReleaseGeometry(geometry);
    detail::throw_if_error(device, "geometry");
  }
  rtcCommitScene(impl_->scene);
  detail::throw_if_error(device, "rtcCommitScene");
}

RayScene::~RayScene() = default;

RayHit RayScene::intersect(const Ray& ray, double t_min, double t_max) const {
  RayHit hit;
  impl_->intersect_all(std::span(&ray, 1), std::span(&hit, 1), t_min, t_max);
  return hit;
}

std::vector<RayHit> RayScene::intersect(std::span<const Ray> rays, unsigned threads) const {
  std::vector<RayHit> hits(rays.size());
  parallel_ray_chunks(rays.size(), threads, [&](std::size_t begin, std::size_t end) {
    intersect_into(rays.subspan(begin, end - begin), std::span(hits).subspan(begin, end - begin));
  });
  return hits;
}

void RayScene::intersect_into(std::span<const Ray> rays, std::span<RayHit> out) const {
  if (out.size() != rays.size()) throw std::invalid_argument("RayScene::intersect_into: sizes differ");
  impl_->intersect_all(rays, out, 0, std::numeric_limits<double>::infinity());
}

bool RayScene::occluded(const Ray& ray, double t_min, double t_max) const {
  if (!(std::max(t_min, 0.0) < t_max)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = to_rtc(ray, t_min, t_max);
  rtcOccluded1(impl_->scene, &context, &r);
  return r.tfar == -std::numeric_limits<float>::infinity();  // Embree's "occluded" mark
}

const geom::Aabb& RayScene::bounds() const noexcept { return impl_->bounds; }

std::size_t RayScene::triangle_count() const noexcept { return impl_->triangles.size(); }

void RayScene::intersect_coherent(std::span<const Ray> rays, float t_max, std::span<PacketHit> out) const {
  if (rays.size() > kPacketSize || out.size() != rays.size())
    throw std::invalid_argument("RayScene::intersect_coherent: at most 16 rays, one result each");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit16 p;
  alignas(64) int valid[kPacketSize];
  if (rays.empty()) return;
  for (std::size_t k = 0; k < kPacketSize; ++k) {
    valid[k] = k < rays.size() ? -1 : 0;
    set_lane(p, k, rays[k < rays.size() ? k : 0], 0, t_max);  // idle lanes: a copy of a real ray
  }
  rtcIntersect16(valid, impl_->scene, &context, &p);
  for (std::size_t k = 0; k < rays.size(); ++k)
    out[k] = p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? PacketHit{} : PacketHit{true, p.hit.primID[k], p.ray.tfar[k]};
}

std::optional<ClosestPoint> RayScene::closest_point(const geom::Vec3& p, double radius) const {
  return detail::closest_point(impl_->scene, impl_->triangles.data(), p, radius);
}

}  // namespace seampath::raycast
