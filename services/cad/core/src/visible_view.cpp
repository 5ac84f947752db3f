// Views for the visible surface (paper §5): validation, the orthographic image plane and the
// frustum tests.
#include "visible_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>


namespace seampath::cad::detail {

namespace {

using geom::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();

tl::unexpected<VisibilityError> invalid(const char* what) {
  return tl::unexpected(VisibilityError{VisibilityErrorCode::invalid_view, what});
}

// Largest coordinate magnitude plus the diagonal: the scale of Embree's float rounding.
double float_scale(const geom::Aabb& box, const Vec3& origin) {
  const double m = std::max({box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff(), origin.cwiseAbs().maxCoeff()});
  return m + box.extent().norm();
}

tl::expected<ViewGeometry, VisibilityError> perspective(const PerspectiveView& v, const geom::Aabb& box) {
  const auto q = geom::normalize(v.pose.rotation);
  if (!q || !v.pose.position.allFinite()) return invalid("camera pose must be finite with a non-zero quaternion");
  if (!(v.fx > 0 && v.fy > 0 && std::isfinite(v.fx) && std::isfinite(v.fy)))
    return invalid("fx and fy must be positive");
  if (!std::isfinite(v.cx) || !std::isfinite(v.cy)) return invalid("cx and cy must be finite");
  if (v.width <= 0 || v.height <= 0) return invalid("width and height must be positive");
  if (!(v.near_mm >= 0 && std::isfinite(v.near_mm) && v.near_mm < v.far_mm))
    return invalid("need 0 <= near_mm < far_mm");
  ViewGeometry g;
  g.perspective = true;
  g.origin = v.pose.position;
  g.R_base_cam = q->toRotationMatrix();
  g.width = v.width, g.height = v.height;
  g.fx = v.fx, g.fy = v.fy, g.cx = v.cx, g.cy = v.cy, g.near_mm = v.near_mm, g.far_mm = v.far_mm;
  g.float_scale_mm = float_scale(box, g.origin);
  g.diagonal_mm = box.extent().norm();
  return g;
}

// The image plane's axes: "right" from the base axis least aligned with the direction (the best
// conditioned choice), "down" = direction × right, so (right, down, direction) is right-handed.
tl::expected<ViewGeometry, VisibilityError> orthographic(const OrthographicView& v, const geom::Aabb& box) {
  const double len = v.direction.norm();
  if (!(len > 0) || !std::isfinite(len)) return invalid("direction must be finite and non-zero");
  if (v.width <= 0 || v.height <= 0) return invalid("width and height must be positive");
  const Vec3 d = v.direction / len;
  Eigen::Index axis = 0;
  d.cwiseAbs().minCoeff(&axis);
  const Vec3 right = (Vec3::Unit(axis) - d[axis] * d).normalized();
  ViewGeometry g;
  g.perspective = false;
  g.R_base_cam << right, d.cross(right), d;
  g.width = v.width, g.height = v.height;
  // The box's extent in the camera axes, from its 8 corners.
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? box.max.x() : box.min.x(), (k & 2) ? box.max.y() : box.min.y(),
                      (k & 4) ? box.max.z() : box.min.z());
    const Vec3 c = g.R_base_cam.transpose() * corner;
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  }
  g.step_c = (hi.x() - lo.x()) / v.width;
  g.step_r = (hi.y() - lo.y()) / v.height;
  g.c0 = lo.x() + 0.5 * g.step_c;
  g.r0 = lo.y() + 0.5 * g.step_r;
  g.origin = lo.z() * d;  // camera frame = base frame rotated, shifted along d onto the plane
  g.float_scale_mm = float_scale(box, Vec3::Zero());
  g.diagonal_mm = box.extent().norm();
  return g;
}

}  // namespace

tl::expected<ViewGeometry, VisibilityError> resolve_view(const View& view, const geom::Aabb& box) {
  if (const auto* p = std::get_if<PerspectiveView>(&view)) return perspective(*p, box);
  return orthographic(std::get<OrthographicView>(view), box);
}

tl::expected<std::vector<ResolvedView>, VisibilityError> resolve_views(const VisibilityOptions& options,
                                                                      const geom::Aabb& box) {
  std::vector<ResolvedView> out;
  out.reserve(1 + options.more_views.size());
  for (std::size_t k = 0; k <= options.more_views.size(); ++k) {
    const View& view = k ? options.more_views[k - 1].view : options.view;
    const auto& second = k ? options.more_views[k - 1].second_centre : options.second_centre;
    auto geometry = resolve_view(view, box);
    if (!geometry) {
      geometry.error().view = k;
      return tl::unexpected(geometry.error());
    }
    if (second && !second->allFinite())
      return tl::unexpected(VisibilityError{VisibilityErrorCode::invalid_options, "second_centre must be finite", k});
    const double limit = std::clamp(options.max_incidence_deg, 0.0, 90.0) * M_PI / 180;
    out.push_back({*geometry, second, options.max_incidence_deg < 90 ? std::cos(limit) : -1.0});
  }
  return out;
}

// Pixel centres sit at integer coordinates (OpenCV), so the image spans [−0.5, size − 0.5].
Placement placement(const ViewGeometry& view, const geom::Vec3& p) {
  if (!view.perspective) return Placement::inside;
  const Vec3 pc = view.R_base_cam.transpose() * (p - view.origin);
  if (!(pc.z() > 0)) return Placement::outside_image;
  const double u = view.fx * pc.x() / pc.z() + view.cx, v = view.fy * pc.y() / pc.z() + view.cy;
  if (!(u >= -0.5 && u <= view.width - 0.5 && v >= -0.5 && v <= view.height - 0.5)) return Placement::outside_image;
  return pc.z() >= view.near_mm && pc.z() <= view.far_mm ? Placement::inside : Placement::outside_range;
}

// The side planes pass through the centre: u ≥ −0.5 ⇔ fx·x + (cx + 0.5)·z ≥ 0 for z > 0, etc.
std::uint8_t frustum_outcode(const ViewGeometry& view, const geom::Vec3& p) {
  if (!view.perspective) return 0;
  const Vec3 q = view.R_base_cam.transpose() * (p - view.origin);
  const double w = view.width - 0.5, h = view.height - 0.5;
  return static_cast<std::uint8_t>((q.z() < view.near_mm) | (q.z() > view.far_mm) << 1 |
                                   (view.fx * q.x() + (view.cx + 0.5) * q.z() < 0) << 2 |
                                   (view.fx * q.x() + (view.cx - w) * q.z() > 0) << 3 |
                                   (view.fy * q.y() + (view.cy + 0.5) * q.z() < 0) << 4 |
                                   (view.fy * q.y() + (view.cy - h) * q.z() > 0) << 5);
}

}  // namespace seampath::cad::detail
