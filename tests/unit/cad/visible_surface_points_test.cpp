// Per-control-point visibility (issue 15): each point's state against one and several views, on a
// floor with a wall whose ray geometry is worked out by hand in the comments.
#include "seampath/cad/point_visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace seampath::cad {
namespace {

using geom::Vec3;
using S = PointState;

// Floor z = 0 over [−200, 200]² (normal +z); wall x = 50, y ∈ [−20, 20], z ∈ [0, 40] (normal −x).
geom::TriangleMesh floor_and_wall() {
  geom::TriangleMesh m;
  m.vertices = {{-200, -200, 0}, {200, -200, 0}, {200, 200, 0}, {-200, 200, 0},
                {50, -20, 0},    {50, 20, 0},    {50, 20, 40},  {50, -20, 40}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 7, 6}, {4, 6, 5}};
  return m;
}

// Looking straight down from `eye` (camera x → +x, y → −y), f = 500 px, 1001² px: ±100.1 mm of
// x and y at depth 100.
PerspectiveView down_camera(const Vec3& eye, double near_mm = 1) {
  PerspectiveView v;
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  v.pose = {eye, Eigen::Quaterniond(R)};
  v.fx = v.fy = 500;
  v.cx = v.cy = 500;
  v.width = v.height = 1001;
  v.near_mm = near_mm;
  return v;
}

const Vec3 kProjector(-200, 0, 20);

// Probes 0.5 mm from each weld point towards its approach point:
//   0 (−50, 0, 0.5)   in front of the wall: camera and projector see it;
//   1 (60, 0, 0.5)    behind it: the line from (0, 0, 100) crosses x = 50 at z = 100 − 99.5·50/60 = 17.1 < 40;
//   2 (90, 0, 0.5)    camera line crosses at z = 44.7 > 40, projector line at 20 − 19.5·250/290 = 3.2 < 40;
//   3 (−150, 0, 0.5)  column 500 − 500·150/99.5 = −254: outside the image;
//   4 (49.5, 0, 30)   on the wall's face, depth 70: in the image (column 854), nearer than near = 75;
//   5 the wall's foot (50, 0, 0), approach along the corner's bisector: probe (49.65, 0, 0.35),
//     reached by both lines without grazing either face.
std::vector<ControlPointSight> points() {
  return {{{-50, 0, 0}, {-50, 0, 20}}, {{60, 0, 0}, {60, 0, 20}},  {{90, 0, 0}, {90, 0, 20}},
          {{-150, 0, 0}, {-150, 0, 20}}, {{50, 0, 30}, {30, 0, 30}}, {{50, 0, 0}, {40, 0, 10}}};
}

VisibilityOptions scanner(std::vector<ViewPair> more = {}) {
  VisibilityOptions o;
  o.view = down_camera({0, 0, 100}, 75);
  o.second_centre = kProjector;
  o.more_views = std::move(more);
  return o;
}

class PointVisibility : public ::testing::Test {
 protected:
  geom::TriangleMesh mesh = floor_and_wall();
  raycast::RayScene scene{mesh};
};

TEST_F(PointVisibility, OneViewNamesTheFirstTestThatFails) {
  const auto r = point_visibility(scene, scanner(), points());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(*r, (std::vector<S>{S::visible, S::occluded, S::shadowed, S::outside_view, S::out_of_range, S::visible}));
}

TEST_F(PointVisibility, APointSeenByAnyViewIsVisible) {
  // A second camera at (150, 0, 100) with no projector, images x ∈ [49.9, 250.1] at depth 100:
  // probes 1 and 2 are seen from it without crossing the wall; probe 4 (depth 70: x ∈ [79.9,
  // 220.1]) is outside its image, so the first view's out_of_range, which got further, stays.
  const auto r = point_visibility(scene, scanner({{down_camera({150, 0, 100}), std::nullopt}}), points());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(*r, (std::vector<S>{S::visible, S::visible, S::visible, S::outside_view, S::out_of_range, S::visible}));
}

TEST_F(PointVisibility, UnseenPointsTakeTheStateOfTheViewThatGotFurthest) {
  // The same second camera lit by the first projector: its line to probe 1 crosses x = 50 at
  // z = 20 − 19.5·250/260 = 1.25 < 40, so probe 1 is occluded in view 1 but shadowed in view 2.
  const auto r = point_visibility(scene, scanner({{down_camera({150, 0, 100}), kProjector}}), points());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(*r, (std::vector<S>{S::visible, S::shadowed, S::shadowed, S::outside_view, S::out_of_range, S::visible}));
}

TEST_F(PointVisibility, OrthographicViewsLookBackAlongTheirDirection) {
  // Along +x: the ray back from probes 1 and 2 (x = 60, 90; z = 0.5) meets the wall; no image edge
  // and no depth range.
  VisibilityOptions o;
  o.view = OrthographicView{Vec3(1, 0, 0)};
  const auto r = point_visibility(scene, o, points());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(*r, (std::vector<S>{S::visible, S::occluded, S::occluded, S::visible, S::visible, S::visible}));
}

TEST_F(PointVisibility, NamesAndErrors) {
  EXPECT_EQ(to_string(S::visible), "visible");
  EXPECT_EQ(to_string(S::outside_view), "outside_view");
  EXPECT_EQ(to_string(S::out_of_range), "out_of_range");
  EXPECT_EQ(to_string(S::occluded), "occluded");
  EXPECT_EQ(to_string(S::shadowed), "shadowed");
  const auto none = point_visibility(scene, scanner(), {});
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->empty());

  auto pts = points();
  pts[3].approach = pts[3].weld;
  auto r = point_visibility(scene, scanner(), pts);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::invalid_point);
  EXPECT_EQ(r.error().point, 3u);
  pts = points();
  pts[2].weld.y() = std::nan("");
  r = point_visibility(scene, scanner(), pts);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().point, 2u);
  auto bad = down_camera({0, 0, 100});
  bad.far_mm = 0.5;  // below near
  r = point_visibility(scene, scanner({{bad, std::nullopt}}), points());
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::invalid_view);
  EXPECT_EQ(r.error().view, 1u);
}

}  // namespace
}  // namespace seampath::cad
