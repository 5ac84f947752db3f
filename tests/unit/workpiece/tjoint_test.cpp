// The sample T-joint: plate boxes where the options put them, and the deformed web leaning about
// its seam (corner positions worked out by hand).
#include "seampath/workpiece/tjoint.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace seampath;

TEST(TJoint, NominalPlates) {
  const workpiece::TJointOptions o;
  const geom::TriangleMesh m = workpiece::tjoint_mesh(o);
  ASSERT_EQ(m.vertices.size(), 16u);
  ASSERT_EQ(m.triangles.size(), 24u);
  const geom::Aabb b = m.bbox();
  EXPECT_EQ(b.min, geom::Vec3(0, -80, 0));
  EXPECT_EQ(b.max, geom::Vec3(200, 80, 110));
  EXPECT_EQ(workpiece::tjoint_seam_point(o, 50), geom::Vec3(50, 5, 10));
  const geom::Vec3 u = workpiece::tjoint_seam_bisector();
  EXPECT_NEAR(u.y(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(u.z(), std::sqrt(0.5), 1e-15);
}

TEST(TJoint, DeformedWebLeansAboutItsSeam) {
  workpiece::TJointOptions o;
  o.web_tilt_deg = 2;
  const geom::TriangleMesh m = workpiece::tjoint_mesh(o);
  // Web vertices are 8..15 (box corner bits x=1, y=2, z=4). Its +y foot (corner bit y set, z not)
  // stays on the seam; its +y top edge, 100 mm above the foot, moves by 100·(sin 2°, cos 2° − 1).
  const double s = std::sin(2 * M_PI / 180), c = std::cos(2 * M_PI / 180);
  const geom::Vec3 foot = m.vertices[8 + 2], top = m.vertices[8 + 2 + 4];
  EXPECT_NEAR((foot - geom::Vec3(0, 5, 10)).norm(), 0, 1e-12);
  EXPECT_NEAR((top - geom::Vec3(0, 5 + 100 * s, 10 + 100 * c)).norm(), 0, 1e-12);
  // The flange does not move.
  EXPECT_EQ(m.vertices[0], geom::Vec3(0, -80, 0));
}

}  // namespace
