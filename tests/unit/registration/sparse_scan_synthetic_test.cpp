// Sparse scans (issue 15): a control point whose faces each hold one stripe is measured on the
// registered CAD's faces moved onto the scan (ScanSurface::intersect_line_on_faces), and a
// direction of the pose that only a handful of pairs see is reported weak.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <span>

#include <gtest/gtest.h>

#include "seampath/registration/icp.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// One stripe across a corner of a floor (z = floor_z) and a wall (y = wall_y): the points of the
// plane x = 2 every 0.3 mm, 1–20 mm out on each face, σ 0.02 mm, with the faces' normals.
geom::PointCloud one_stripe(double floor_z, double wall_y) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0, 0.02);
  geom::PointCloud c;
  for (double s = 1; s <= 20; s += 0.3) {
    c.points.emplace_back(2, s, floor_z + g(rng));
    c.normals.push_back(Vec3::UnitZ());
    c.points.emplace_back(2, wall_y + g(rng), s);
    c.normals.push_back(Vec3::UnitY());
  }
  return c;
}

// The CAD's corner is at y = z = 0; the real floor lies 0.4 mm higher and the wall 0.3 mm
// back. A stripe's line leaves each plane's tilt unknown: the scan's points fit no plane. The
// CAD's faces, moved along their normals onto the stripe, put the seam at y = −0.3, z = 0.4.
TEST(ModelFaces, OneStripeAcrossACornerMeasuresTheSeam) {
  auto s = ScanSurface::from_cloud(one_stripe(0.4, -0.3));
  ASSERT_TRUE(s);
  const Vec3 d = Vec3(0, -1, -1).normalized();
  const Vec3 p = Vec3(0, 0, 0) - 5 * d;  // the registered weld point's line, 5 mm out
  const LineHit free = s->intersect_line(p, d, 20);
  EXPECT_FALSE(free.hit) << "the probe fitted a plane to one stripe";
  const ModelFace faces[] = {{Vec3::UnitZ(), 0}, {Vec3::UnitY(), 0}};
  const LineHit h = s->intersect_line_on_faces(p, d, 20, faces);
  ASSERT_TRUE(h.hit) << h.miss;
  EXPECT_TRUE(h.seam);
  // Within 4 of its own σ (and 0.02 mm: σ 0.02 mm over the dozen points of each face nearest the line).
  EXPECT_NEAR(h.point.y(), -0.3, std::min(0.02, 4 * std::sqrt(h.covariance(1, 1))));
  EXPECT_NEAR(h.point.z(), 0.4, std::min(0.02, 4 * std::sqrt(h.covariance(2, 2))));
  EXPECT_NEAR(h.point.x(), 0.0, 1e-9);  // the seam's point nearest the line
  EXPECT_GT(h.covariance.trace(), 1e-6);
  EXPECT_LT(std::sqrt(h.covariance.trace()), 0.02);

  // One face only (the floor): the line meets it where the stripe puts it.
  const Vec3 down(0, 0.3, -1);
  const Vec3 q = Vec3(2, 10, 5);
  const LineHit f = s->intersect_line_on_faces(q, down.normalized(), 20, std::span(faces, 1));
  ASSERT_TRUE(f.hit) << f.miss;
  EXPECT_FALSE(f.seam);
  EXPECT_NEAR(f.point.z(), 0.4, 0.02);  // σ 0.02 mm, a dozen points near the line
  // No scan points on the given face near the line: missed, not guessed.
  const ModelFace elsewhere[] = {{Vec3::UnitX(), 50}};
  EXPECT_FALSE(s->intersect_line_on_faces(q, Vec3::UnitX(), 20, elsewhere).hit);
}

// The same corner with the floor's stripe alone (the wall holds no scan point near the line):
// the seam is the floor moved onto its stripe (z = 0.4) meeting the wall where the registered
// CAD has it (y = 0), not the line's crossing with the floor, which would sit 0.4 mm off the
// wall. Its noise is the floor's alone, across z; the wall's share is the pose's, named for the
// caller by the wall's normal and the point's gain along it (1 across y for a square corner).
TEST(ModelFaces, OneFaceScannedMeetsTheOtherWhereTheCadHasIt) {
  geom::PointCloud floor_only = one_stripe(0.4, -0.3);
  geom::PointCloud c;
  for (std::size_t i = 0; i < floor_only.points.size(); i += 2)
    c.points.push_back(floor_only.points[i]), c.normals.push_back(floor_only.normals[i]);
  auto s = ScanSurface::from_cloud(std::move(c));
  ASSERT_TRUE(s);
  const Vec3 d = Vec3(0, -1, -1).normalized();
  const Vec3 p = Vec3(0, 0, 0) - 5 * d;
  const ModelFace faces[] = {{Vec3::UnitZ(), 0}, {Vec3::UnitY(), 0}};
  const LineHit h = s->intersect_line_on_faces(p, d, 20, faces);
  ASSERT_TRUE(h.hit) << h.miss;
  EXPECT_TRUE(h.seam);
  EXPECT_NEAR(h.point.z(), 0.4, 0.02);   // σ 0.02 mm over a dozen points
  EXPECT_NEAR(h.point.y(), 0.0, 1e-9);   // the registered wall
  EXPECT_NEAR(h.point.x(), 0.0, 1e-9);
  EXPECT_NEAR(h.lateral_mm, 0.4 * std::sqrt(0.5), 0.02);  // the line passes 0.28 mm from that corner
  EXPECT_NEAR(h.covariance(1, 1), 0, 1e-12);  // nothing of the floor's noise across the wall
  EXPECT_GT(h.covariance(2, 2), 0);
  EXPECT_LT(std::sqrt(h.covariance(2, 2)), 0.02);
  EXPECT_NEAR(h.registered_normal.y(), 1, 1e-9);
  EXPECT_NEAR(std::abs(h.registered_gain.y()), 1, 1e-9);
  EXPECT_NEAR(h.registered_gain.z(), 0, 1e-9);
  // A line aimed 0.25 mm beside the CAD's corner (a butt joint's pick beside a plate's edge) is
  // not aimed at it: the line's crossing with the floor, not a snap to the edge.
  const Vec3 beside = p + Vec3(0, 0.25, 0);
  const LineHit b = s->intersect_line_on_faces(beside, d, 20, faces);
  ASSERT_TRUE(b.hit) << b.miss;
  EXPECT_FALSE(b.seam);
  EXPECT_NEAR(b.point.z(), 0.4, 0.02);
  EXPECT_NEAR(b.registered_normal.norm(), 0, 1e-12);
}

// A plate's top face (it fixes z and the tilts) plus its end face x = 50: seen whole, the end
// face fixes the slide along x; with only 3 of its points scanned and sampled, σ/√(Σw·λ) would
// still call x fixed (exact data), but 3 pairs are no evidence: x is weak, with its support.
TEST(Conditioning, ADirectionAHandfulOfPairsSeeIsWeak) {
  auto plate = [](bool whole_end) {
    geom::PointCloud c;
    for (double x = -50; x <= 50; x += 1)
      for (double y = -50; y <= 50; y += 1) c.points.emplace_back(x, y, 10), c.normals.push_back(Vec3::UnitZ());
    for (double y = -50; y <= 50; y += whole_end ? 1 : 40)
      for (double z = 1; z <= 9; z += whole_end ? 1 : 9) c.points.emplace_back(50, y, z), c.normals.push_back(Vec3::UnitX());
    return c;
  };
  auto weak_along_x = [](const IcpResult& r) {
    for (const auto& w : r.conditioning.weak)
      if (w.translation && std::abs(w.axis.x()) > 0.9) return true;
    return false;
  };
  IcpOptions o;
  o.sample_points = 0;
  for (const bool whole : {true, false}) {
    SCOPED_TRACE(whole ? "whole end face" : "3 points of it");
    const geom::PointCloud cad = plate(whole);
    auto s = ScanSurface::from_cloud(plate(whole));
    ASSERT_TRUE(s);
    auto r = register_icp(cad, *s, Eigen::Isometry3d::Identity(), o);
    ASSERT_TRUE(r);
    EXPECT_EQ(weak_along_x(*r), !whole);
    if (!whole) {
      for (const auto& w : r->conditioning.weak)
        if (w.translation && std::abs(w.axis.x()) > 0.9) {
          EXPECT_LT(w.support, 20);
        }
    }
  }
}

}  // namespace
}  // namespace seampath::registration
