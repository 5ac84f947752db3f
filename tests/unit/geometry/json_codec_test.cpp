// Expectations are written out by hand (JSON literals, pointers, messages), not derived from the
// code under test.
#include "seampath/geometry_json/json_codec.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

namespace seampath::geom {
namespace {

using nlohmann::json;

constexpr double kTight = 1e-12;
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The pointer of a decode error; "<ok>" when decoding unexpectedly succeeded.
template <class T>
std::string pointer_of(const Decoded<T>& d) {
  return d ? "<ok>" : d.error().pointer;
}

json pose_json(json position, json quaternion) {
  return json{{"position", std::move(position)}, {"quaternion", std::move(quaternion)}};
}

json identity_rows() {
  return json::parse("[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]");
}

// ---- points --------------------------------------------------------------------------------

TEST(PointCodec, RoundTrip) {
  const Vec3 p(1.5, -2.25, 1e-300);
  const json j = encode_point(p);
  EXPECT_EQ(j, json::parse("[1.5, -2.25, 1e-300]"));
  const auto back = decode_point(json::parse(j.dump()));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, p);  // 17 significant digits survive dump/parse exactly
}

TEST(PointCodec, AcceptsIntegers) {
  const auto p = decode_point(json::parse("[1, -2, 3]"));
  ASSERT_TRUE(p);
  EXPECT_EQ(*p, Vec3(1, -2, 3));
}

TEST(PointCodec, Errors) {
  EXPECT_EQ(pointer_of(decode_point(json::parse("[1, 2]"))), "");
  EXPECT_EQ(pointer_of(decode_point(json::parse("[1, 2, 3, 4]"))), "");
  EXPECT_EQ(pointer_of(decode_point(json::parse("{\"x\": 1}"))), "");
  EXPECT_EQ(pointer_of(decode_point(json::parse("[1, \"2\", 3]"))), "/1");
  EXPECT_EQ(pointer_of(decode_point(json::parse("[1, 2, null]"))), "/2");
  EXPECT_EQ(pointer_of(decode_point(json::parse("[true, 2, 3]"))), "/0");
  EXPECT_EQ(pointer_of(decode_point(json::array({1.0, 2.0, kInf}))), "/2");
  EXPECT_EQ(pointer_of(decode_point(json::array({kNaN, 2.0, 3.0}))), "/0");
  EXPECT_EQ(pointer_of(decode_point(json::array({1.0, -kInf, 3.0}), "/origin")), "/origin/1");

  const auto wrong_length = decode_point(json::parse("[1, 2]"), "/p");
  ASSERT_FALSE(wrong_length);
  EXPECT_EQ(wrong_length.error(), (FieldError{"/p", "must be an array of 3 numbers (got 2 elements)"}));
  const auto wrong_type = decode_point(json::parse("[1, \"2\", 3]"));
  ASSERT_FALSE(wrong_type);
  EXPECT_EQ(wrong_type.error().message, "must be a number (got string)");
  const auto infinite = decode_point(json::array({1.0, 2.0, kInf}));
  ASSERT_FALSE(infinite);
  EXPECT_EQ(infinite.error().message, "must be a finite number (got inf)");
}

TEST(PointCodec, OverflowingLiteralNeverReachesTheDecoder) {
  // nlohmann rejects 1e400 while parsing, so inf can only come from a json built in code (above).
  json parsed;  // (void) does not silence GCC's warn_unused_result on parse()
  EXPECT_THROW(parsed = json::parse("[1e400, 0, 0]"), json::out_of_range);
}

// ---- poses ---------------------------------------------------------------------------------

TEST(PoseCodec, QuarterTurnAboutZMapsXToY) {
  const double h = std::sqrt(0.5);  // cos(45°) = sin(45°)
  const auto T = decode_pose_isometry(pose_json({0, 0, 0}, {h, 0, 0, h}));
  ASSERT_TRUE(T) << T.error().message;
  const Vec3 y = *T * Vec3(1, 0, 0);
  EXPECT_NEAR((y - Vec3(0, 1, 0)).cwiseAbs().maxCoeff(), 0.0, kTight);
}

TEST(PoseCodec, QuaternionIsWFirst) {
  // [0,1,0,0] in w-first order is a half turn about x: (0,1,0) -> (0,-1,0), (1,0,0) fixed.
  // Read as x-first it would be a half turn about y instead.
  const auto T = decode_pose_isometry(pose_json({1, 2, 3}, {0, 1, 0, 0}));
  ASSERT_TRUE(T);
  EXPECT_NEAR((*T * Vec3(0, 1, 0) - Vec3(1, 1, 3)).norm(), 0.0, kTight);
  EXPECT_NEAR((*T * Vec3(1, 0, 0) - Vec3(2, 2, 3)).norm(), 0.0, kTight);
}

TEST(PoseCodec, RoundTripAndCanonicalSign) {
  const Pose pose{Vec3(100, -50, 25.5), Eigen::Quaterniond(-0.5, 0.5, 0.5, -0.5)};
  const json j = encode_pose(pose);
  // w < 0 is written as the equivalent quaternion with w > 0.
  EXPECT_EQ(j, json::parse(R"({"position":[100,-50,25.5],"quaternion":[0.5,-0.5,-0.5,0.5]})"));
  const auto back = decode_pose(j);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->position, pose.position);
  EXPECT_NEAR(std::abs(back->rotation.dot(pose.rotation)), 1.0, kTight);
}

TEST(PoseCodec, IsometryRoundTrip) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(2.5, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  T.translation() = Vec3(-7, 8, 9);
  const json j = encode_pose(T);
  EXPECT_GE(j["quaternion"][0].get<double>(), 0.0);
  const auto back = decode_pose_isometry(j);
  ASSERT_TRUE(back);
  EXPECT_NEAR((back->matrix() - T.matrix()).cwiseAbs().maxCoeff(), 0.0, kTight);
}

TEST(PoseCodec, NonUnitQuaternionIsRejectedNotNormalised) {
  const auto half = decode_pose(pose_json({0, 0, 0}, {0.5, 0, 0, 0}));
  ASSERT_FALSE(half);
  EXPECT_EQ(half.error(), (FieldError{"/quaternion", "quaternion must have unit norm (|q| = 0.5)"}));

  const auto nested = decode_pose(pose_json({0, 0, 0}, {0.5, 0, 0, 0}), "/scans/0/robot_pose");
  ASSERT_FALSE(nested);
  EXPECT_EQ(nested.error().pointer, "/scans/0/robot_pose/quaternion");

  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, 0}, {0, 0, 0, 0}))), "/quaternion");
  // Within the 1e-6 tolerance the quaternion is accepted as given.
  EXPECT_TRUE(decode_pose(pose_json({0, 0, 0}, {1 + 5e-7, 0, 0, 0})));
  EXPECT_FALSE(decode_pose(pose_json({0, 0, 0}, {1 + 5e-6, 0, 0, 0})));
}

TEST(PoseCodec, FieldErrors) {
  const json q = {1, 0, 0, 0};
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, kInf}, q))), "/position/2");
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, kNaN}, q), "/cad/pose")), "/cad/pose/position/2");
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0}, q))), "/position");
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, 0}, {1, 0, 0}))), "/quaternion");
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, 0}, {1, 0, "0", 0}))), "/quaternion/2");
  EXPECT_EQ(pointer_of(decode_pose(pose_json({0, 0, 0}, {1, 0, 0, kInf}))), "/quaternion/3");
  EXPECT_EQ(pointer_of(decode_pose(json{{"quaternion", q}}, "/view")), "/view/position");
  EXPECT_EQ(pointer_of(decode_pose(json{{"position", {0, 0, 0}}})), "/quaternion");
  EXPECT_EQ(pointer_of(decode_pose(json::array(), "/hand_eye")), "/hand_eye");
  const auto missing = decode_pose(json{{"position", {0, 0, 0}}});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "is required");
}

// ---- 4x4 transforms ------------------------------------------------------------------------

TEST(TransformCodec, RowMajorTranslationInColumnThree) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(1, 2, 3);
  const json j = encode_transform(T);
  EXPECT_EQ(j, json::parse("[[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]]"));
  EXPECT_EQ(j[0][3], 1);
  EXPECT_EQ(j[1][3], 2);
  EXPECT_EQ(j[2][3], 3);

  const auto back = decode_transform(json::parse("[[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]]"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->translation(), Vec3(1, 2, 3));
}

TEST(TransformCodec, RotationRowsAreRows) {
  // Quarter turn about z: row 0 is [0,-1,0], so (1,0,0) -> (0,1,0).
  const auto T = decode_transform(json::parse("[[0,-1,0,0],[1,0,0,0],[0,0,1,0],[0,0,0,1]]"));
  ASSERT_TRUE(T);
  EXPECT_NEAR((*T * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm(), 0.0, kTight);
}

TEST(TransformCodec, RoundTrip) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-1.1, Vec3(0.3, 0.4, -0.2).normalized()).toRotationMatrix();
  T.translation() = Vec3(12.5, -0.125, 1e3);
  const auto back = decode_transform(json::parse(encode_transform(T).dump()));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->matrix(), T.matrix());
}

TEST(TransformCodec, ShapeAndNumberErrors) {
  EXPECT_EQ(pointer_of(decode_transform(json::parse("[[1,0,0,0],[0,1,0,0],[0,0,1,0]]"))), "");
  EXPECT_EQ(pointer_of(decode_transform(json::parse("{\"rows\": []}"), "/transform")), "/transform");
  EXPECT_EQ(pointer_of(decode_transform(json::parse("[[1,0,0,0],[0,1,0],[0,0,1,0],[0,0,0,1]]"))), "/1");
  EXPECT_EQ(pointer_of(decode_transform(json::parse("[[1,0,0,0],[0,1,0,0],[0,0,1,\"0\"],[0,0,0,1]]"))),
            "/2/3");
  json inf_rows = identity_rows();
  inf_rows[0][3] = kInf;
  EXPECT_EQ(pointer_of(decode_transform(inf_rows, "/scans/1/hand_eye")), "/scans/1/hand_eye/0/3");
}

TEST(TransformCodec, BadLastRow) {
  const auto bad = decode_transform(json::parse("[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]"));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), (FieldError{"/3", "last row must be [0, 0, 0, 1] (got [0, 0, 1, 1])"}));
  json tiny = identity_rows();
  tiny[3][0] = 1e-10;  // within 1e-9: accepted
  EXPECT_TRUE(decode_transform(tiny));
  tiny[3][0] = 1e-8;
  EXPECT_EQ(pointer_of(decode_transform(tiny, "/transform")), "/transform/3");
}

TEST(TransformCodec, NonRigidRotationBlock) {
  // Scaled (2x along x), sheared and mirrored blocks are all rejected at the matrix itself.
  EXPECT_EQ(pointer_of(decode_transform(json::parse("[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"),
                                        "/T")),
            "/T");
  EXPECT_EQ(pointer_of(decode_transform(json::parse("[[1,0.1,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"))),
            "");
  const auto mirrored = decode_transform(json::parse("[[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]"));
  ASSERT_FALSE(mirrored);
  EXPECT_EQ(mirrored.error().pointer, "");
  EXPECT_EQ(mirrored.error().message, "rotation block must have determinant +1 (got a reflection)");
  // Rounding well inside 1e-6 is accepted.
  json nearly = identity_rows();
  nearly[0][1] = 1e-8;
  EXPECT_TRUE(decode_transform(nearly));
}

// ---- boxes ---------------------------------------------------------------------------------

TEST(AabbCodec, RoundTrip) {
  const Aabb box{Vec3(-1, 0, 2), Vec3(3, 0, 2.5)};  // degenerate in y: still a box
  const json j = encode_aabb(box);
  EXPECT_EQ(j, json::parse(R"({"min":[-1,0,2],"max":[3,0,2.5]})"));
  const auto back = decode_aabb(j);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->min, box.min);
  EXPECT_EQ(back->max, box.max);
}

TEST(AabbCodec, Errors) {
  EXPECT_EQ(pointer_of(decode_aabb(json::parse(R"({"min":[0,0,0]})"), "/bbox")), "/bbox/max");
  EXPECT_EQ(pointer_of(decode_aabb(json::parse(R"({"min":[0,0],"max":[1,1,1]})"))), "/min");
  EXPECT_EQ(pointer_of(decode_aabb(json::parse("[0,0,0]"))), "");
  const auto inverted = decode_aabb(json::parse(R"({"min":[0,0,0],"max":[1,-1,1]})"));
  ASSERT_FALSE(inverted);
  EXPECT_EQ(inverted.error(), (FieldError{"/max/1", "max must not be below min (-1 < 0)"}));
}

}  // namespace
}  // namespace seampath::geom
