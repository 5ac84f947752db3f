// Visible surface on a box: which face, how uniform, how many, the depth images, the errors.
#include "seampath/cad/visible_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace seampath::cad {
namespace {

using geom::Vec3;

// A parallelogram corner + s·e1 + t·e2 cut at the given fractions; outward normal e1 × e2.
void add_quad(geom::TriangleMesh& m, const Vec3& o, const Vec3& e1, const Vec3& e2, std::vector<double> s = {0, 1},
              std::vector<double> t = {0, 1}) {
  const int base = static_cast<int>(m.vertices.size()), ns = static_cast<int>(s.size());
  for (double b : t)
    for (double a : s) m.vertices.push_back(o + a * e1 + b * e2);
  for (int j = 0; j + 1 < static_cast<int>(t.size()); ++j)
    for (int i = 0; i + 1 < ns; ++i) {
      const int v = base + j * ns + i;
      m.triangles.emplace_back(v, v + 1, v + ns + 1);
      m.triangles.emplace_back(v, v + ns + 1, v + ns);
    }
}

// [0,10]×[0,20]×[0,30]; the face x = 0 cut unevenly, so its triangles differ in area.
geom::TriangleMesh box() {
  geom::TriangleMesh m;
  const Vec3 X(10, 0, 0), Y(0, 20, 0), Z(0, 0, 30), O = Vec3::Zero();
  add_quad(m, O, Z, Y, {0, 0.1, 0.65, 1}, {0, 0.3, 1});  // x = 0, normal −x
  add_quad(m, X, Y, Z);                                 // x = 10
  add_quad(m, O, X, Z);                                 // y = 0
  add_quad(m, Y, Z, X);                                 // y = 20
  add_quad(m, O, Y, X);                                 // z = 0
  add_quad(m, Z, X, Y);                                 // z = 30
  return m;
}

// Camera at (−100, 10, 15) looking along +x: camera x → base +y, camera y (down) → base +z.
PerspectiveView side_camera(int size = 101) {
  PerspectiveView v;
  Eigen::Matrix3d R;
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // columns (0,1,0), (0,0,1), (1,0,0)
  v.pose = {Vec3(-100, 10, 15), Eigen::Quaterniond(R)};
  v.fx = v.fy = 100;
  v.cx = v.cy = (size - 1) / 2.0;
  v.width = v.height = size;
  return v;
}

VisibilityOptions with_view(std::variant<PerspectiveView, OrthographicView> view, std::size_t n = 2000) {
  VisibilityOptions o;
  o.view = view;
  o.max_points = n;
  return o;
}

class VisibleBox : public ::testing::Test {
 protected:
  geom::TriangleMesh mesh = box();
  seampath::raycast::RayScene scene{mesh};
};

void expect_on_face_x0(const VisibleSurface& s) {
  ASSERT_FALSE(s.samples.points.empty());
  ASSERT_TRUE(s.samples.has_normals());
  ASSERT_EQ(s.triangles.size(), s.samples.points.size());
  for (std::size_t i = 0; i < s.samples.points.size(); ++i) {
    const Vec3& p = s.samples.points[i];
    EXPECT_LT(std::abs(p.x()), 1e-9);
    EXPECT_TRUE(p.y() >= 0 && p.y() <= 20 && p.z() >= 0 && p.z() <= 30);
    EXPECT_TRUE(s.samples.normals[i].isApprox(Vec3(-1, 0, 0), 1e-15));
    EXPECT_LT(s.triangles[i], 12u);  // the 12 triangles of the face x = 0 come first
  }
}

TEST_F(VisibleBox, OrthographicAlongPlusXSeesOnlyFaceX0) {
  const auto s = sample_visible_surface(scene, mesh, with_view(OrthographicView{Vec3(1, 0, 0)}));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->samples.points.size(), 2000u);
  expect_on_face_x0(*s);
  EXPECT_NEAR(s->visible_area_mm2, 600, 1e-9);  // every candidate is visible
}

TEST_F(VisibleBox, PerspectiveFromMinusXSeesOnlyFaceX0) {
  const auto s = sample_visible_surface(scene, mesh, with_view(side_camera()));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->samples.points.size(), 2000u);
  expect_on_face_x0(*s);
}

TEST_F(VisibleBox, SamplesAreUniformByArea) {
  const std::size_t n = 20000;
  const auto s = sample_visible_surface(scene, mesh, with_view(OrthographicView{Vec3(1, 0, 0)}, n));
  ASSERT_TRUE(s.has_value());
  ASSERT_EQ(s->samples.points.size(), n);
  int cells[4][4] = {};
  for (const Vec3& p : s->samples.points)
    ++cells[std::min(3, static_cast<int>(p.y() / 5))][std::min(3, static_cast<int>(p.z() / 7.5))];
  // Binomial(n, 1/16): mean 1250, σ = sqrt(n·(1/16)·(15/16)) ≈ 34.2.
  const double mean = n / 16.0, sigma = std::sqrt(n * (1 / 16.0) * (15 / 16.0));
  for (const auto& row : cells)
    for (int count : row) EXPECT_NEAR(count, mean, 5 * sigma);
}

TEST(VisibleSurface, UniformByAreaAcrossManyTiles) {
  // 100×100 mm floor on a quadratic grid (cells from 0.04 to 3.96 mm wide: areas differ 10⁴-fold),
  // 5000 triangles in 5 tiles of 1024, plus a degenerate and a back-facing triangle never drawn.
  std::vector<double> f;
  for (int i = 0; i <= 50; ++i) f.push_back((i / 50.0) * (i / 50.0));
  geom::TriangleMesh m;
  add_quad(m, Vec3::Zero(), Vec3(100, 0, 0), Vec3(0, 100, 0), f, f);
  m.vertices.push_back({50, 50, -5});
  m.triangles.emplace_back(1, 0, static_cast<int>(m.vertices.size()) - 1);  // under the floor, facing away
  m.triangles.emplace_back(0, 0, 1);                                         // degenerate
  const seampath::raycast::RayScene scene(m);
  const std::size_t n = 20000;
  const auto s = sample_visible_surface(scene, m, with_view(OrthographicView{Vec3(0, 0, -1)}, n));
  ASSERT_TRUE(s.has_value());
  ASSERT_EQ(s->samples.points.size(), n);
  int cells[4][4] = {};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = s->samples.points[i];
    ASSERT_EQ(p.z(), 0);
    ASSERT_LT(s->triangles[i], 5000u);
    ++cells[std::min(3, static_cast<int>(p.x() / 25))][std::min(3, static_cast<int>(p.y() / 25))];
  }
  const double mean = n / 16.0, sigma = std::sqrt(n * (1 / 16.0) * (15 / 16.0));
  for (const auto& row : cells)
    for (int count : row) EXPECT_NEAR(count, mean, 5 * sigma);
  EXPECT_NEAR(s->visible_area_mm2, 10000, 1e-6);
}

TEST_F(VisibleBox, DensityGivesCountFromVisibleArea) {
  auto o = with_view(side_camera(), 1'000'000);
  o.density_per_mm2 = 1;
  const auto s = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(static_cast<double>(s->samples.points.size()), 600, 5 * std::sqrt(600.0));
  expect_on_face_x0(*s);
}

TEST_F(VisibleBox, SameSeedSamePointsWhateverTheThreads) {
  auto o = with_view(side_camera(), 500);
  o.seed = 42;
  o.threads = 1;
  const auto a = sample_visible_surface(scene, mesh, o);
  o.threads = 2;
  const auto b = sample_visible_surface(scene, mesh, o);
  o.seed = 43;
  const auto c = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->samples.points, b->samples.points);
  EXPECT_EQ(a->triangles, b->triangles);
  EXPECT_NE(a->samples.points, c->samples.points);
}

TEST_F(VisibleBox, NarrowFrustumKeepsOnlyWhatTheImageCovers) {
  // 11×11 pixels at 100 px/100 mm: y ∈ 10 ± 5.5, z ∈ 15 ± 5.5, i.e. 121 mm² of the face.
  const auto s = sample_visible_surface(scene, mesh, with_view(side_camera(11), 5000));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->samples.points.size(), 5000u);
  for (const Vec3& p : s->samples.points) {
    EXPECT_TRUE(p.y() >= 4.5 - 1e-9 && p.y() <= 15.5 + 1e-9 && p.z() >= 9.5 - 1e-9 && p.z() <= 20.5 + 1e-9);
  }
  EXPECT_NEAR(s->visible_area_mm2, 121, 0.05 * 121);
}

TEST_F(VisibleBox, PerspectiveDepthImageIsZDepth) {
  auto o = with_view(side_camera());
  o.want_depth_image = true;
  const auto s = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(s.has_value() && s->depth.has_value());
  const DepthImage& d = *s->depth;
  ASSERT_EQ(d.width, 101);
  ASSERT_EQ(d.depth_mm.size(), 101u * 101u);
  // Pixel (c, r) meets x = 0 at y = c − 40, z = r − 35, at z depth 100 whatever the pixel.
  for (int r = 0; r < 101; ++r)
    for (int c = 0; c < 101; ++c) {
      const float z = d.depth_mm[static_cast<std::size_t>(r * 101 + c)];
      if (c > 40 && c < 60 && r > 35 && r < 65) {
        EXPECT_NEAR(z, 100, 1e-4) << c << "," << r;
      } else if (c < 40 || c > 60 || r < 35 || r > 65) {
        EXPECT_TRUE(std::isinf(z)) << c << "," << r;
      }
    }
}

TEST_F(VisibleBox, OrthographicDepthImageStartsAtTheBox) {
  auto o = with_view(OrthographicView{Vec3(2, 0, 0), 64, 32});
  o.want_depth_image = true;
  const auto s = sample_visible_surface(scene, mesh, o);
  ASSERT_TRUE(s.has_value() && s->depth.has_value());
  const DepthImage& d = *s->depth;
  for (float z : d.depth_mm) EXPECT_NEAR(z, 0, 1e-6);  // the face x = 0 fills the box's projection
  // Right = +y (base axis least aligned with x), down = x × y = +z; pixel centres inside the face.
  EXPECT_TRUE(d.pixel_right.isApprox(Vec3(0, 20.0 / 64, 0)));
  EXPECT_TRUE(d.pixel_down.isApprox(Vec3(0, 0, 30.0 / 32)));
  EXPECT_TRUE(d.plane_origin.isApprox(Vec3(0, 10.0 / 64, 15.0 / 32)));
}

TEST_F(VisibleBox, DepthRangeOutsideThePartSeesNothing) {
  auto near_far = side_camera();
  near_far.far_mm = 50;  // the face is at depth 100
  auto r = sample_visible_surface(scene, mesh, with_view(near_far));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::nothing_visible);
  near_far.near_mm = 150, near_far.far_mm = 1000;  // the whole box is nearer than near
  r = sample_visible_surface(scene, mesh, with_view(near_far));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, VisibilityErrorCode::nothing_visible);
}

TEST_F(VisibleBox, InvalidViewsAndOptions) {
  auto expect_code = [&](const VisibilityOptions& o, VisibilityErrorCode code) {
    const auto r = sample_visible_surface(scene, mesh, o);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().code, code) << r.error().message;
  };
  auto v = side_camera();
  v.fx = 0;
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  v = side_camera(), v.fy = -1;
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  v = side_camera(), v.width = 0;
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  v = side_camera(), v.height = -3;
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  v = side_camera(), v.near_mm = 10, v.far_mm = 10;
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  v = side_camera(), v.pose.rotation = Eigen::Quaterniond(0, 0, 0, 0);
  expect_code(with_view(v), VisibilityErrorCode::invalid_view);
  expect_code(with_view(OrthographicView{Vec3::Zero()}), VisibilityErrorCode::invalid_view);
  expect_code(with_view(OrthographicView{Vec3(1, 0, 0), 0, 10}), VisibilityErrorCode::invalid_view);
  auto o = with_view(side_camera());
  o.density_per_mm2 = -1;
  expect_code(o, VisibilityErrorCode::invalid_options);
  // Looking away from the box (along −x from x = −100).
  v = side_camera(), v.pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ())) * v.pose.rotation;
  expect_code(with_view(v), VisibilityErrorCode::nothing_visible);
}

}  // namespace
}  // namespace seampath::cad
