// visible_request (issue 15): where the job's visible CAD surface is seen from. Every image scan's
// scanner in scan order (the first as the view, the rest as more_views), each with its projector
// as second centre and the calibration's depth range; values worked out by hand from DESIGN.md §4.
#include "seampath/orchestrator/job_view.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "seampath/geometry_json/json_codec.hpp"

namespace seampath::orchestrator {
namespace {

using Eigen::Vector3d;

// Ds 100, Dp 400, P 1/1000, 1280 × 1024, principal point (h0 640, v0 512), depth range 250–450.
nlohmann::json image_scan(const nlohmann::json& robot_pose) {
  return {{"image", "sha256:" + std::string(64, 'a')},
          {"calibration", {{"Ds", 100}, {"Dp", 400}, {"W", 10}, {"P", 0.001}, {"v0", 512}, {"h0", 640},
                           {"width", 1280}, {"height", 1024}, {"n_min", -30}, {"n_max", 30}, {"depth_range_mm", {250, 450}}}},
          {"robot_pose", robot_pose},
          {"hand_eye", {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}}}};
}

const nlohmann::json kIdentity = {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}};
// 90° about z, then 100 mm along y.
const nlohmann::json kTurned = {{"position", {0, 100, 0}}, {"quaternion", {std::sqrt(0.5), 0, 0, std::sqrt(0.5)}}};

Vector3d point(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// The camera of a view: centre, forward axis (its z) and rows' axis (its y) in the base frame.
void expect_camera(const nlohmann::json& perspective, const Vector3d& centre, const Vector3d& forward, const Vector3d& down) {
  auto T = geom::decode_pose_isometry(perspective["pose"]);
  ASSERT_TRUE(T);
  EXPECT_TRUE(T->translation().isApprox(centre, 1e-9)) << T->translation().transpose();
  EXPECT_TRUE(T->linear().col(2).isApprox(forward, 1e-9)) << T->linear().col(2).transpose();
  EXPECT_TRUE(T->linear().col(1).isApprox(down, 1e-9)) << T->linear().col(1).transpose();
  EXPECT_EQ(perspective["fx"], 1000.0);  // 1 / P
  EXPECT_EQ(perspective["cx"], 640.0);
  EXPECT_EQ(perspective["cy"], 512.0);
  EXPECT_EQ(perspective["width"], 1280);
  EXPECT_EQ(perspective["near_mm"], 250);  // the scanner's depth range d = Dp − x_S, the camera's z
  EXPECT_EQ(perspective["far_mm"], 450);
}

TEST(VisibleRequest, EveryImageScanIsAViewWithItsProjector) {
  // Scan 0 at S = base: camera (Dp, 0, Ds) = (400, 0, 100) looking along −x, rows along −z;
  // projector (400, 0, 0). Scan 1 turned 90° about z and moved to y = 100: camera (0, 500, 100)
  // looking along −y, projector (0, 500, 0). The cloud between them has no view.
  nlohmann::json job = {{"scans", {image_scan(kIdentity), {{"cloud", "sha256:" + std::string(64, 'b')}}, image_scan(kTurned)}},
                        {"visible", {{"max_points", 5000}, {"seed", 4}}}};
  auto body = visible_request(job);
  ASSERT_TRUE(body) << body.error();
  expect_camera((*body)["view"]["perspective"], {400, 0, 100}, {-1, 0, 0}, {0, 0, -1});
  EXPECT_TRUE(point((*body)["second_centre"]).isApprox(Vector3d(400, 0, 0), 1e-9));
  ASSERT_EQ((*body)["more_views"].size(), 1u);
  const auto& second = (*body)["more_views"][0];
  expect_camera(second["view"]["perspective"], {0, 500, 100}, {0, -1, 0}, {0, 0, -1});
  EXPECT_TRUE(point(second["second_centre"]).isApprox(Vector3d(0, 500, 0), 1e-9));
  EXPECT_EQ((*body)["max_points"], 5000);  // the job's sampling options pass through
  EXPECT_EQ((*body)["seed"], 4);
  EXPECT_FALSE(body->contains("max_incidence_deg"));  // no limit (grazing faces hold stripes), unless the job sets one
  job["visible"]["max_incidence_deg"] = 60;
  EXPECT_EQ((*visible_request(job))["max_incidence_deg"], 60);
}

TEST(VisibleRequest, OneImageScanHasNoMoreViewsAndAnExplicitViewWins) {
  auto one = visible_request({{"scans", {image_scan(kIdentity)}}});
  ASSERT_TRUE(one);
  EXPECT_FALSE(one->contains("more_views"));
  auto chosen = visible_request({{"scans", {image_scan(kIdentity), image_scan(kTurned)}},
                                 {"view", {{"eye", {0, 0, 300}}, {"target", {0, 0, 0}}}}});
  ASSERT_TRUE(chosen);
  EXPECT_FALSE(chosen->contains("more_views"));
  EXPECT_FALSE(chosen->contains("second_centre"));
  EXPECT_FALSE(chosen->contains("max_incidence_deg"));  // an explicit view is no scanner
  EXPECT_TRUE(point((*chosen)["view"]["perspective"]["pose"]["position"]).isApprox(Vector3d(0, 0, 300)));
  EXPECT_FALSE(visible_request({{"scans", {{{"cloud", "sha256:" + std::string(64, 'b')}}}}}));  // nothing to see from
}

TEST(VisibleRequest, ControlPointsBecomeWeldAndApproachPoints) {
  const nlohmann::json cps = {{{"index", 0}, {"p1", {0, 0, 50}}, {"p2", {0, 0, 10}}, {"u", {0, 0, -40}}},
                              {{"index", 1}, {"p1", {10, 0, 50}}, {"p2", {10, 0, 10}}, {"u", {0, 0, -40}}}};
  EXPECT_EQ(visibility_points(cps), nlohmann::json({{{"weld", {0, 0, 10}}, {"approach", {0, 0, 50}}},
                                                    {{"weld", {10, 0, 10}}, {"approach", {10, 0, 50}}}}));
}

}  // namespace
}  // namespace seampath::orchestrator
