#pragma once
// The paper's §5 (eq. 11): only the CAD surface the scanner can see takes part in registration.
// A depth buffer by exact per-pixel ray casting, and points sampled uniformly by area over the
// visible surface, each kept only if the view centre(s) see it (exact ray test).
//
// Why this approach: a z-buffer rasteriser would make visibility depend on the pixel grid (a
// sample near a silhouette or under a thin occluder is decided by a pixel ~1 mm wide), while
// one Embree ray per sample decides each point exactly and costs far less than the image itself.
// So the depth image is only an output (per-pixel rays into the RayScene's Embree scene, as
// 4×4 packets, in parallel), and sampling is rejection sampling: candidates uniform by area over
// the candidate triangles (a two-level CDF over areas: tiles of 1024 triangles, then triangles;
// mt19937_64(seed); barycentrics by the sqrt trick), each kept if it is front-facing, inside the
// frustum and depth range, and unoccluded from the centre (and the second centre): RayScene::occluded
// on the segment, stopped 1e-6 of its length (plus Embree's float rounding) short of the point.
// Candidate triangles are those that can hold a visible point at all: non-degenerate, facing
// every centre of a view (a plane faces a point or not as a whole) and not wholly outside one of
// that view's frustum planes. That cull is exact, so it changes the cost, not the distribution.
// Sample count: max_points, or density × visible area, where visible area = candidate area ×
// accepted / drawn, refined after each batch; at most 50× the count's upper bound are drawn.
// Deterministic for a seed whatever `threads` is: candidates are drawn in order on one thread,
// only the ray tests run in parallel.
// Several views (issue 15: scans from several poses): the surface is the union of what they see.
// A triangle is a candidate if any view's cull keeps it, and a candidate point is kept if any view
// (its centre and, where given, its second centre) sees it. Each point of the union is drawn
// once, so where views overlap the density is not doubled, and the area estimate is the union's.
#include <cstdint>
#include <string>
#include <tl/expected.hpp>
#include <optional>
#include <variant>
#include <vector>

#include "seampath/raycast/ray_scene.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::cad {

struct PerspectiveView {
  geom::Pose pose;  // camera → base; OpenCV camera axes (z forward, x right, y down)
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  double near_mm = 1, far_mm = 1e5;
};

struct OrthographicView {
  geom::Vec3 direction;   // viewing direction (from the viewer towards the part)
  int width = 1024, height = 1024;  // the buffer covers the mesh's bounding box seen along direction
};

using View = std::variant<PerspectiveView, OrthographicView>;

// A further view and the second centre that must also see a point for this view to count.
struct ViewPair {
  View view;
  std::optional<geom::Vec3> second_centre;
};

struct VisibilityOptions {
  View view;
  // A second centre that must also see each point (a structured-light projector).
  std::optional<geom::Vec3> second_centre;
  // More views, each with its own second centre: a point is visible if any view sees it. The
  // depth image stays `view`'s.
  std::vector<ViewPair> more_views;
  // A sample farther than this from facing a centre (the angle between its normal and the line
  // to the centre; orthographic: the viewing direction) is not seen: a scanner measures nothing
  // at grazing incidence, so such surface must not be matched against a scan that cannot have
  // it. 90: no limit.
  double max_incidence_deg = 90;
  double density_per_mm2 = 0;      // samples per mm² of visible area (0: use max_points)
  std::size_t max_points = 20000;  // upper bound on the number of samples
  std::uint64_t seed = 1;
  bool want_depth_image = false;
  unsigned threads = 0;            // ray-casting threads; 0 = one per core (results do not depend on it)
};

// Perspective: the first hit along each pixel-centre ray, as its z in the camera frame; +inf where
// the ray hits nothing or its first hit lies outside [near, far] (a surface in front of near
// still hides what lies behind it, as it does for the samples).
// Orthographic: rays along the unit direction from an image plane perpendicular to it through
// the bounding-box corner nearest the viewer, stretched to cover the box's projection; pixel
// (c, r) starts at plane_origin + c·pixel_right + r·pixel_down; depth = distance from the plane.
// (pixel_right, pixel_down, direction) is right-handed, like OpenCV's (x, y, z).
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth_mm;  // row-major; +inf where no surface
  geom::Vec3 plane_origin = geom::Vec3::Zero();  // orthographic only (zero for perspective)
  geom::Vec3 pixel_right = geom::Vec3::Zero();
  geom::Vec3 pixel_down = geom::Vec3::Zero();
};

struct VisibleSurface {
  geom::PointCloud samples;            // points + unit normals (facing the viewer)
  std::vector<std::uint32_t> triangles;  // source triangle of each sample
  double visible_area_mm2 = 0;         // candidate area × accepted / drawn (a binomial estimate)
  std::optional<DepthImage> depth;
};

// invalid_view: fx/fy/width/height ≤ 0, near < 0 or near ≥ far (far may be +inf), a zero pose
// quaternion, a zero direction, anything else non-finite; invalid_options: density < 0 or NaN, a
// non-finite second centre; nothing_visible: no candidate triangle, or none of the candidates
// drawn was visible; invalid_point (point_visibility.hpp): a non-finite point, or an approach
// point equal to its weld point.
enum class VisibilityErrorCode { invalid_view, invalid_options, nothing_visible, invalid_point };
struct VisibilityError {
  VisibilityErrorCode code;
  std::string message;
  // Which view an invalid_view or a second centre's invalid_options is about: 0 = `view`,
  // k = more_views[k − 1]; which point an invalid_point is about.
  std::size_t view = 0;
  std::size_t point = 0;
};

// `scene` must be built from `mesh` (whose indices RayScene has therefore checked); a scene with
// another triangle count throws std::invalid_argument.
tl::expected<VisibleSurface, VisibilityError> sample_visible_surface(const raycast::RayScene& scene,
                                                                      const geom::TriangleMesh& mesh,
                                                                      const VisibilityOptions& options);

}  // namespace seampath::cad
