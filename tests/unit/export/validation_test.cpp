// Input checks of export_programs (issue 6 point 4): each bad input is named by its pointer.
#include <gtest/gtest.h>

#include <limits>

#include "export_fixture.hpp"

namespace seampath::programs {
namespace {

std::string pointer_of(const ExportRequest& r) {
  auto result = export_programs(r);
  return result ? "<accepted>" : result.error().pointer;
}

TEST(ExportValidation, TheFixtureIsValid) { EXPECT_EQ(pointer_of(testing::three_point_request()), "<accepted>"); }

TEST(ExportValidation, NonFiniteNumbers) {
  auto r = testing::three_point_request();
  r.control_points[1].weld.position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pointer_of(r), "/path/1/weld/position");
  r = testing::three_point_request();
  r.control_points[2].retreat.rotation.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pointer_of(r), "/path/2/retreat/quaternion");
  r = testing::three_point_request();
  r.settings.tool.cog_mm.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pointer_of(r), "/settings/tool/cog_mm");
  r = testing::three_point_request();
  r.settings.speeds.weld = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pointer_of(r), "/settings/speeds_mm_s/weld");
}

TEST(ExportValidation, QuaternionsMustBeUnitWithin1e6) {
  auto r = testing::three_point_request();
  r.control_points[0].approach.rotation.coeffs() *= 1 + 2e-6;
  EXPECT_EQ(pointer_of(r), "/path/0/approach/quaternion");
  r = testing::three_point_request();
  r.control_points[0].approach.rotation.coeffs() *= 1 + 0.5e-6;  // inside the tolerance
  EXPECT_EQ(pointer_of(r), "<accepted>");
  r = testing::three_point_request();
  r.settings.work_object.frame.rotation = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(pointer_of(r), "/settings/work_object/frame/quaternion");
}

TEST(ExportValidation, NoTwoConsecutiveIdenticalTargets) {
  auto r = testing::three_point_request();
  r.control_points[1].weld = r.control_points[0].weld;
  EXPECT_EQ(pointer_of(r), "/path/1/weld");
  r = testing::three_point_request();
  r.control_points[0].approach = r.control_points[0].weld;
  EXPECT_EQ(pointer_of(r), "/path/0/weld");
  // The same position with another orientation is a move (a reorientation), not a duplicate.
  r = testing::three_point_request();
  r.control_points[1].weld.position = r.control_points[0].weld.position;
  r.control_points[1].weld.rotation = r.control_points[1].weld.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(pointer_of(r), "<accepted>");
  // Retreats and approaches the program does not visit may repeat each other.
  r = testing::three_point_request();
  r.control_points[1].approach = r.control_points[0].retreat;
  EXPECT_EQ(pointer_of(r), "<accepted>");
}

TEST(ExportValidation, NamesValidForTheLanguages) {
  auto r = testing::three_point_request();
  r.settings.program = "1stSeam";
  EXPECT_EQ(pointer_of(r), "/settings/program");
  r.settings.program = "Seam-1";
  EXPECT_EQ(pointer_of(r), "/settings/program");
  r = testing::three_point_request();
  r.settings.module = std::string(33, 'M');  // RAPID: at most 32
  EXPECT_EQ(pointer_of(r), "/settings/module");
  r.settings.module = std::string(32, 'M');
  EXPECT_EQ(pointer_of(r), "<accepted>");
  r = testing::three_point_request();
  r.settings.program = std::string(25, 'P');  // KRL: at most 24
  EXPECT_EQ(pointer_of(r), "/settings/program");
  r.formats = {Format::rapid};  // RAPID alone takes 25
  EXPECT_EQ(pointer_of(r), "<accepted>");
  r = testing::three_point_request();
  r.settings.tool.name = "PROC";  // RAPID reserved word
  EXPECT_EQ(pointer_of(r), "/settings/tool/name");
  r = testing::three_point_request();
  r.settings.work_object.name = "pWeld2";  // a name the export generates
  EXPECT_EQ(pointer_of(r), "/settings/work_object/name");
  r = testing::three_point_request();
  r.settings.tool.name = "WOBJTABLE";  // the work object's name in other case: RAPID is case-insensitive
  EXPECT_EQ(pointer_of(r), "/settings/work_object/name");
  r = testing::three_point_request();
  r.settings.process->weld_data = "";
  EXPECT_EQ(pointer_of(r), "/settings/process/weld_data");
}

TEST(ExportValidation, SettingsRanges) {
  auto r = testing::three_point_request();
  r.settings.tool.mass_kg = 0;
  EXPECT_EQ(pointer_of(r), "/settings/tool/mass_kg");
  r = testing::three_point_request();
  r.settings.speeds.approach = -5;
  EXPECT_EQ(pointer_of(r), "/settings/speeds_mm_s/approach");
  r = testing::three_point_request();
  r.settings.blending.weld_cnt = 101;
  EXPECT_EQ(pointer_of(r), "/settings/blending/weld_cnt");
  r = testing::three_point_request();
  r.settings.tool_axes = {{0, +1}, {0, -1}};  // x and z on the same method axis
  EXPECT_EQ(pointer_of(r), "/settings/tool_axes/z");
  r = testing::three_point_request();
  r.settings.fanuc.user_tool = 0;
  EXPECT_EQ(pointer_of(r), "/settings/fanuc/user_tool");
}

TEST(ExportValidation, PathShape) {
  auto r = testing::three_point_request();
  r.control_points.clear();
  EXPECT_EQ(pointer_of(r), "/path");
  r = testing::three_point_request();
  r.control_points.resize(1);  // one weld point cannot start and end an arc
  EXPECT_EQ(pointer_of(r), "/path");
  r.settings.process.reset();
  EXPECT_EQ(pointer_of(r), "<accepted>");
  r = testing::three_point_request();
  r.formats = {Format::rapid, Format::xml, Format::rapid};
  EXPECT_EQ(pointer_of(r), "/formats/2");
  r.formats.clear();
  EXPECT_EQ(pointer_of(r), "/formats");
}

}  // namespace
}  // namespace seampath::programs
