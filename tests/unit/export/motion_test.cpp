// The motion each robot language gets: speeds in its units, blending or exact stops, the arc
// instructions, and the warnings where a language cannot say what was asked.
#include <gtest/gtest.h>

#include "export_fixture.hpp"

namespace seampath::programs {
namespace {

std::string text_of(const ExportResult& r, const std::string& key) {
  for (const ProgramFile& f : r.files)
    if (f.key == key) return f.text;
  return {};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ExportMotion, SpeedsInEachLanguagesUnits) {
  auto r = export_programs(testing::three_point_request());  // approach 150, weld 8, retreat 200 mm/s
  ASSERT_TRUE(r);
  const std::string src = text_of(*r, "krl_src");
  EXPECT_TRUE(has(src, "$VEL.CP=0.150000\n  LIN XWELD1\n"));  // KRL: m/s
  EXPECT_TRUE(has(src, "$VEL.CP=0.008000\n"));
  EXPECT_TRUE(has(src, "$VEL.CP=0.200000\n  LIN XRETREAT3\n"));
  const std::string ls = text_of(*r, "ls");
  EXPECT_TRUE(has(ls, ":L P[3] 8mm/sec CNT50 ;"));
  EXPECT_TRUE(has(ls, ":L P[5] 200mm/sec FINE ;"));
  const std::string rapid = text_of(*r, "rapid");
  EXPECT_TRUE(has(rapid, "CONST speeddata vWeld := [8.0000,500,5000,1000];"));
}

TEST(ExportMotion, OnePointWithoutArcAndWithoutBlending) {
  ExportRequest req = testing::three_point_request();
  req.control_points.resize(1);
  req.settings.process.reset();
  req.settings.blending = {0, 0, 0, 0};
  auto r = export_programs(req);
  ASSERT_TRUE(r);
  const std::string rapid = text_of(*r, "rapid");
  EXPECT_TRUE(has(rapid, "    MoveJ pApproach1, vApproach, fine, tTorch \\WObj:=wobjTable;\n"
                         "    MoveL pWeld1, vApproach, fine, tTorch \\WObj:=wobjTable;\n"
                         "    MoveL pRetreat1, vRetreat, fine, tTorch \\WObj:=wobjTable;\n"));
  EXPECT_FALSE(has(rapid, "zonedata"));
  EXPECT_FALSE(has(rapid, "Arc"));
  const std::string src = text_of(*r, "krl_src");
  EXPECT_FALSE(has(src, "C_DIS"));
  EXPECT_TRUE(has(src, "  PTP XAPPROACH1\n"));
  const std::string ls = text_of(*r, "ls");
  EXPECT_TRUE(has(ls, ":J P[1] 100% FINE ;"));
  EXPECT_FALSE(has(ls, "Arc"));
  EXPECT_TRUE(has(ls, "LINE_COUNT\t= 5;"));
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_EQ(r->summary.moves, 3u);
  EXPECT_EQ(r->summary.weld_length_mm, 0.0);
}

TEST(ExportMotion, WarningsSayWhatALanguageCannotHold) {
  ExportRequest req = testing::three_point_request();
  req.settings.speeds.weld = 7.5;  // FANUC: whole mm/sec
  auto r = export_programs(req);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->warnings.size(), 2u);
  EXPECT_TRUE(has(r->warnings[0], "krl"));
  EXPECT_TRUE(has(r->warnings[1], "ls"));
  EXPECT_TRUE(has(text_of(*r, "ls"), ":L P[3] 8mm/sec CNT50 ;"));
  EXPECT_TRUE(has(text_of(*r, "krl_src"), "$VEL.CP=0.007500\n"));
}

TEST(ExportMotion, ManyPointsBlendOnlyInside) {
  ExportRequest req = testing::three_point_request();
  const ControlPoint last = req.control_points.back();
  for (int k = 1; k <= 3; ++k) {  // three more weld points further along +x (the wobj is rotated: its -y)
    ControlPoint c = last;
    for (geom::Pose* p : {&c.approach, &c.weld, &c.retreat}) p->position.x() += 50 * k;
    req.control_points.push_back(c);
  }
  auto r = export_programs(req);
  ASSERT_TRUE(r);
  const std::string rapid = text_of(*r, "rapid");
  EXPECT_TRUE(has(rapid, "ArcLStart pWeld1, vApproach, seamTee, weldTee, fine,"));
  for (const char* inner : {"ArcL pWeld2,", "ArcL pWeld3,", "ArcL pWeld4,", "ArcL pWeld5,"})
    EXPECT_TRUE(has(rapid, std::string(inner) + " vWeld, seamTee, weldTee, zWeld,")) << inner;
  EXPECT_TRUE(has(rapid, "ArcLEnd pWeld6, vWeld, seamTee, weldTee, fine,"));
  EXPECT_NEAR(r->summary.weld_length_mm, 250.0, 1e-9);
}

}  // namespace
}  // namespace seampath::programs
