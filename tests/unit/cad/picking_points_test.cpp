// Picks on a scan's points (online mode, issue 15): a pick's ray has no point of its own to
// prefer, so the probe tries every radius up to 48 mm and takes a corner found at any of them, a
// face's crossing only where the face is known: three stripes or more, and not past their edge.
// The clouds are stripes as a structured-light scanner leaves them, lines 20 mm apart, 0.25 mm
// between points; the expected hits are by hand.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "seampath/cad/picking.hpp"
#include "seampath/cloud/line_probe.hpp"

namespace seampath::cad {
namespace {

using geom::Vec3;

// A line of points from a + s·e, s ∈ [0, length], every 0.25 mm.
void line(std::vector<Vec3>& out, const Vec3& a, const Vec3& e, double length) {
  for (double s = 0; s <= length + 1e-9; s += 0.25) out.push_back(a + s * e);
}

// normals: one per point (a scan's grid normals), or none.
Pick pick_one(const std::vector<Vec3>& points, const raycast::Ray& ray, std::vector<Vec3> normals = {}) {
  geom::Aabb box;
  for (const Vec3& p : points) box.extend(p);
  const cloud::PointProbe probe(points, std::move(normals));
  const std::vector<raycast::Ray> rays{ray};
  return pick_on_points(probe, box, rays).front();
}

// A fillet corner (floor z = 0 for y ≥ 0, wall y = 0 for z ≥ 0) scanned with stripes nearly along
// the seam: lines along x at y = 4, 24, 44 on the floor and z = 4, 24, 44 on the wall. The two
// lines nearest the corner lie in one plane across it (normal (0, 1, 1)/√2), which is all a
// cylinder of up to 12 mm about the ray holds; from 24 mm on, both faces are fitted and meet at
// the corner line. By hand: the ray from (0, 30, 30) along (0, −1, −1) meets it at the origin
// (the plane across the corner would give (0, 2, 2), 2.8 mm before it).
TEST(PickOnPoints, ACornerFoundAtAWiderRadiusWinsOverAPlaneAcrossIt) {
  std::vector<Vec3> pts;
  for (const double o : {4.0, 24.0, 44.0}) {
    line(pts, Vec3(-60, o, 0), Vec3::UnitX(), 120);
    line(pts, Vec3(-60, 0, o), Vec3::UnitX(), 120);
  }
  const Pick p = pick_one(pts, {Vec3(0, 30, 30), Vec3(0, -1, -1).normalized()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3::Zero()).norm(), 0.05) << p.p2.transpose();
}

// A flat face between stripes (lines along x at y = 0, ±20, ±40 on z = 0): the ray down through
// (5, 10) meets no point within 10 mm; the cylinder of 48 mm holds five stripes of the plane
// (those of 12 and 24 mm two, which fit any plane through both).
TEST(PickOnPoints, AFaceBetweenStripesIsCrossedWhereThreeStripesHoldIt) {
  std::vector<Vec3> pts;
  for (const double y : {-40.0, -20.0, 0.0, 20.0, 40.0}) line(pts, Vec3(-60, y, 0), Vec3::UnitX(), 120);
  const Pick p = pick_one(pts, {Vec3(5, 10, 50), -Vec3::UnitZ()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3(5, 10, 0)).norm(), 0.01) << p.p2.transpose();
}

// Two planes fitted beside the ray can meet where neither has points: a plate z = 0 ending at
// y = 1.5 (stripes across it at x = 0, ±20, ±40) and, 2 mm beyond its edge, a wall y = 2 whose
// points start 26 mm up. Their corner line (x, 2, 0) passes 2 mm from the ray down through
// (0, 0), within the 2.5 mm a corner captures, but the wall's points lie 26 mm from it, more than
// half of any cylinder's radius (up to 48 mm): no corner. By hand, the pick is the plate's
// crossing at the origin (the corner would put it 2 mm off, on the wall's foot in the air).
TEST(PickOnPoints, ACornerWhereOneFaceHasNoPointsIsNoCorner) {
  std::vector<Vec3> pts;
  for (const double x : {-40.0, -20.0, 0.0, 20.0, 40.0}) {
    line(pts, Vec3(x, -30, 0), Vec3::UnitY(), 31.5);
    line(pts, Vec3(x, 2, 26), Vec3::UnitZ(), 30);
  }
  const Pick p = pick_one(pts, {Vec3(0, 0, 80), -Vec3::UnitZ()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3::Zero()).norm(), 0.01) << p.p2.transpose();
}

// Sparse stripes can fit two planes that meet at a shallow angle beside the ray, a corner the
// part does not have (two laps' views with stripes at 15°: 25° and 40°, picks 1.4 and 3.2 mm
// off). A pick's corner needs faces at least 45° apart: a plate z = 0 for y ≤ 2 and a face rising
// 30° from y = 2 meet 2 mm from the ray down through (0, 0); the pick is the plate's crossing at
// the origin, not the crease (2 mm off before 2026-12-24).
TEST(PickOnPoints, AShallowCreaseIsNoCorner) {
  std::vector<Vec3> pts;
  const double t = std::tan(30 * M_PI / 180);
  for (const double x : {-40.0, -20.0, 0.0, 20.0, 40.0}) {
    line(pts, Vec3(x, -30, 0), Vec3::UnitY(), 32);
    line(pts, Vec3(x, 2, 0), Vec3(0, 1, t).normalized(), 30);
  }
  const Pick p = pick_one(pts, {Vec3(0, 0, 80), -Vec3::UnitZ()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3::Zero()).norm(), 0.01) << p.p2.transpose();
}

// Two stripes running along a step's seam, one on each face (a lap's lower plate z = 0 for
// y ≥ 0, stripe at y = 8; its upper plate's top z = 10 for y ≤ 0, stripe at y = −12; the upper
// plate's edge face y = 0 unseen), lie in one plane across the step, y + 2z = 8, whatever the
// faces are, and grid normals taken from both stripes follow it. The ray from (0, 30, 30) at
// the corner meets that plane at (0, 2.67, 2.67), 3.8 mm off; the cylinders of 24 and 48 mm
// hold those two stripes only, so they agreed and the pick was placed there until 2026-12-24.
// Nothing there says where the seam is: no pick.
TEST(PickOnPoints, TwoStripesOnTwoFacesOfAStepAreNoPlane) {
  std::vector<Vec3> pts;
  line(pts, Vec3(-60, 8, 0), Vec3::UnitX(), 120);
  line(pts, Vec3(-60, -12, 10), Vec3::UnitX(), 120);
  const std::vector<Vec3> across(pts.size(), Vec3(0, 1, 2).normalized());
  const Pick p = pick_one(pts, {Vec3(0, 30, 30), Vec3(0, -1, -1).normalized()}, across);
  EXPECT_FALSE(p.hit) << p.p2.transpose();
}

// A plate's plane is not known past its edge: an upper plate z = 10 for y ≤ 0 and a lower one
// z = 0 for y ≥ 0 beside it (stripes across both at x = 0, ±20, ±40), the step's face y = 0
// unseen. The ray from (0, 30, 40) at the step's foot (0, 0, 0) crosses the upper plate's plane
// 10 mm past its edge, at (0, 10, 10): not taken. By hand, the pick is the lower plate's crossing
// at the foot, where its points end.
TEST(PickOnPoints, APlateIsNotCrossedPastItsEdge) {
  std::vector<Vec3> pts;
  for (const double x : {-40.0, -20.0, 0.0, 20.0, 40.0}) {
    line(pts, Vec3(x, -60, 10), Vec3::UnitY(), 60);
    line(pts, Vec3(x, 0, 0), Vec3::UnitY(), 60);
  }
  const Pick p = pick_one(pts, {Vec3(0, 30, 30), Vec3(0, -1, -1).normalized()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3::Zero()).norm(), 0.05) << p.p2.transpose();
}

// A dense scan (a point every 1 mm, not stripes) is an area, not one stripe: a face. By hand, the
// ray down through (0.5, 0.5) meets it there.
TEST(PickOnPoints, ADenseScanIsAFace) {
  std::vector<Vec3> pts;
  for (double x = -50; x <= 50; x += 1)
    for (double y = -50; y <= 50; y += 1) pts.emplace_back(x, y, 0);
  const Pick p = pick_one(pts, {Vec3(0.5, 0.5, 50), -Vec3::UnitZ()});
  ASSERT_TRUE(p.hit);
  EXPECT_LT((p.p2 - Vec3(0.5, 0.5, 0)).norm(), 0.01) << p.p2.transpose();
}

}  // namespace
}  // namespace seampath::cad
