#pragma once
// The paper's §5 (eq. 11): only the CAD surface the scanner can see takes part in registration.
// A depth buffer by exact per-pixel ray casting, and points sampled uniformly by area over the
// visible surface, each kept only if the view centre(s) see it (exact ray test).
#include <cstdint>
#include <string>
#include <tl/expected.hpp>
#include <optional>
#include <variant>
#include <vector>

#include "seampath/cad/ray_scene.hpp"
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

struct VisibilityOptions {
  std::variant<PerspectiveView, OrthographicView> view;
  // A second centre that must also see each point (a structured-light projector).
  std::optional<geom::Vec3> second_centre;
  double density_per_mm2 = 0;      // samples per mm² of visible area (0: use max_points)
  std::size_t max_points = 20000;  // upper bound on the number of samples
  std::uint64_t seed = 1;
  bool want_depth_image = false;
};

struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth_mm;  // row-major; +inf where no surface
};

struct VisibleSurface {
  geom::PointCloud samples;            // points + unit normals (facing the viewer)
  std::vector<std::uint32_t> triangles;  // source triangle of each sample
  double visible_area_mm2 = 0;         // estimated area seen
  std::optional<DepthImage> depth;
};

enum class VisibilityErrorCode { invalid_view, nothing_visible };
struct VisibilityError {
  VisibilityErrorCode code;
  std::string message;
};

tl::expected<VisibleSurface, VisibilityError> sample_visible_surface(const RayScene& scene,
                                                                      const geom::TriangleMesh& mesh,
                                                                      const VisibilityOptions& options);

}  // namespace seampath::cad
