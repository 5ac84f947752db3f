#pragma once
// Private: a perspective or orthographic view resolved once into one camera-like form, shared by
// the candidate cull (visible_area.cpp), the depth pass (visible_depth.cpp) and the per-sample
// test (visible_surface.cpp).
#include <cstdint>
#include <optional>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/cad/visible_surface.hpp"

namespace seampath::cad::detail {

struct ViewGeometry {
  bool perspective = true;
  // Perspective: the camera centre; orthographic: the point where the image plane meets the
  // line through the bounding-box corner nearest the viewer.
  geom::Vec3 origin = geom::Vec3::Zero();
  // Columns: x right, y down, z forward (orthographic: pixel_right, pixel_down, direction; unit).
  Eigen::Matrix3d R_base_cam = Eigen::Matrix3d::Identity();
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0, near_mm = 0, far_mm = 0;  // perspective
  double step_c = 0, step_r = 0;  // orthographic: pixel spacing (mm) along right and down
  double c0 = 0, r0 = 0;          // orthographic: camera-frame (x, y) of pixel (0, 0)
  // Embree intersects in float: coordinates are rounded to about 6e-8 of this (mm).
  double float_scale_mm = 0;
  double diagonal_mm = 0;

  [[nodiscard]] geom::Vec3 direction() const { return R_base_cam.col(2); }
};

// A view resolved, with the second centre that must also see a point for the view to count.
struct ResolvedView {
  ViewGeometry geometry;
  std::optional<geom::Vec3> second;
  double min_cos = -1;  // cos(max_incidence_deg): a sample must face each centre at least this much
};

// Validates the view (invalid_view) and fits an orthographic image plane to the box.
tl::expected<ViewGeometry, VisibilityError> resolve_view(const View& view, const geom::Aabb& box);
// Every view of the options, `view` first and then more_views in order, each validated
// (invalid_view; a non-finite second centre is invalid_options), the error naming its view.
tl::expected<std::vector<ResolvedView>, VisibilityError> resolve_views(const VisibilityOptions& options,
                                                                      const geom::Aabb& box);

// Where p lies for a view: outside the image (or not in front of the centre), in the image but
// outside the depth range [near, far], or inside both (orthographic: always inside).
enum class Placement { outside_image, outside_range, inside };
Placement placement(const ViewGeometry& view, const geom::Vec3& p);
// True when p lies inside the frustum and depth range (always true for orthographic).
inline bool in_view(const ViewGeometry& view, const geom::Vec3& p) { return placement(view, p) == Placement::inside; }
// One bit per frustum plane (near, far, 4 sides) that p lies outside of; 0 for orthographic.
std::uint8_t frustum_outcode(const ViewGeometry& view, const geom::Vec3& p);

// visible_depth.cpp; `scene` built from `mesh`.
DepthImage render_depth(const raycast::RayScene& scene, const geom::TriangleMesh& mesh, const ViewGeometry& view,
                        unsigned threads);

}  // namespace seampath::cad::detail
