// Issue 15: the method beyond its sample's one view. Cases of the sweep's grid (the whole grid:
// bench_view_sweep, docs/view-sweep.md), each through the job's core calls
// (seampath::sweep::run_case). The truth is independent of the method: the pick targets moved by
// the true pose the simulator scanned the part at.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "seampath/sweep/view_sweep.hpp"

namespace {

using namespace seampath;
using workpiece::JointType;

std::string label(const sweep::SweepCase& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s%s, %zu view(s) from e%.0f a%.0f s%.0f, noise %.0f, %.1f° %.1f mm off%s",
                workpiece::to_string(c.joint.type), c.joint.locating_block ? " + block" : "", c.views.size(),
                c.views[0].elevation_deg, c.views[0].azimuth_deg, c.views[0].stripe_deg, c.noise_sigma, c.offset_deg,
                c.offset_mm, c.online ? ", online" : "");
  return buf;
}

void print(const sweep::SweepCase& c, const sweep::CaseOutcome& o) {
  std::printf("%-70s %-8s cover %.2f across %.3f along %.3f%s global %.3f local %.3f\n", label(c).c_str(),
              o.verdict.c_str(), o.coverage(), o.max_across_mm(), o.max_along_mm(),
              o.along_constrained ? "" : " (unconstrained)", o.global_rmse_mm, o.local_rmse_mm);
  for (const auto& r : o.reasons) std::printf("    reason: %s\n", r.c_str());
}

sweep::SweepCase make(JointType type, bool block, sweep::ScanView view, double noise, std::uint64_t seed) {
  sweep::SweepCase c;
  c.joint.type = type, c.joint.locating_block = block;
  c.views = {view};
  c.noise_sigma = noise;
  c.offset_deg = 1.7, c.offset_mm = 3.8;  // the trial
  c.seed = seed;
  return c;
}

// A case of bench_view_sweep's grid (its seed and placement), picked online on its scan.
struct OnlineGridCase {
  JointType type;
  bool block;
  sweep::ScanView view;
  double noise, deg, mm;
  std::uint64_t seed;
};
sweep::SweepCase online_case(const OnlineGridCase& g) {
  sweep::SweepCase c = make(g.type, g.block, g.view, g.noise, g.seed);
  c.offset_deg = g.deg, c.offset_mm = g.mm, c.online = true;
  return c;
}

// Where camera and projector both see the seam: every point measured, ≤ 0.2 mm across the seam,
// ≤ 0.5 mm along it where the scan fixes that direction (else reported unconstrained), proceed.
// The envelope where this holds today (docs/view-sweep.md has the whole grid and where it does
// not): stripes across the seam, image noise σ 2, views 45–65° high and up to 30° turned.
TEST(ViewSweep, SeenSeamsAreMeasuredAcrossEveryJointAndView) {
  std::uint64_t seed = 1;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner}) {
    for (bool block : {false, true}) {
      for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 90}, sweep::ScanView{65, -30, 90}}) {
        const sweep::SweepCase c = make(t, block, v, 2, seed);
        ++seed;
        const sweep::CaseOutcome o = sweep::run_case(c);
        print(c, o);
        SCOPED_TRACE(label(c));
        EXPECT_EQ(o.coverage(), 1.0);
        EXPECT_LE(o.max_across_mm(), 0.2);
        if (o.along_constrained) EXPECT_LE(o.max_along_mm(), 0.5);
        else EXPECT_FALSE(o.notes.empty());  // the unconstrained direction is said
        EXPECT_EQ(o.verdict, "proceed");
      }
    }
  }
}

// Image noise σ 8: this scanner's short baseline (Ds 50 at 600 mm) turns it into ~0.4 mm of
// depth noise a point, too much for 0.2 mm everywhere. Whatever the view, a case either meets
// every criterion or is flagged with its reasons (a weak direction, or the scan's noise named in
// an `uncertain` reason): never a wrong proceed. With stripes across, the CAD's faces moved onto
// a few stripes' points place the seam well enough to proceed; with stripes nearly along the
// seam, onto the points of up to 48 mm about the line, in 4 of the 6 (2 until 2026-12-24, when
// they took 24 mm).
TEST(ViewSweep, NoisyImagesProceedOnlyWhereTheyMeetTheCriteria) {
  std::uint64_t seed = 300;
  int proceed_across = 0, proceed_along = 0;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner}) {
    for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 90}, sweep::ScanView{65, -30, 90},
                                    sweep::ScanView{45, 0, 15}, sweep::ScanView{65, 30, 15}}) {
      const sweep::SweepCase c = make(t, false, v, 8, seed++);
      const sweep::CaseOutcome o = sweep::run_case(c);
      print(c, o);
      SCOPED_TRACE(label(c));
      if (o.verdict != "proceed") {
        EXPECT_FALSE(o.reasons.empty());  // why it is flagged
        continue;
      }
      proceed_across += v.stripe_deg == 90;
      proceed_along += v.stripe_deg == 15;
      EXPECT_EQ(o.coverage(), 1.0);
      EXPECT_LE(o.max_across_mm(), 0.2);
      if (o.along_constrained) {
        EXPECT_LE(o.max_along_mm(), 0.5);
      }
    }
  }
  EXPECT_GE(proceed_across, 6);  // of 9 with stripes across
  EXPECT_GE(proceed_along, 3);   // of 6 with stripes at 15°
}

// Views turned 60° along the seam and stripes oblique to it (45°), σ 2: where such a case
// proceeds it meets every criterion, and at least a third of them proceed (with 45° stripes the
// scan's normals are often guesses and some faces hold one stripe: docs/view-sweep.md).
TEST(ViewSweep, TurnedViewsAndObliqueStripesProceedOnlyWhereRight) {
  std::uint64_t seed = 400;
  int proceed = 0, cases = 0;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner}) {
    for (const sweep::ScanView v : {sweep::ScanView{45, 60, 90}, sweep::ScanView{45, -60, 90}, sweep::ScanView{30, -60, 90},
                                    sweep::ScanView{45, 0, 45}, sweep::ScanView{65, -30, 45}}) {
      const sweep::SweepCase c = make(t, true, v, 2, seed++);
      const sweep::CaseOutcome o = sweep::run_case(c);
      print(c, o);
      SCOPED_TRACE(label(c));
      ++cases;
      if (o.verdict != "proceed") continue;
      ++proceed;
      EXPECT_EQ(o.coverage(), 1.0);
      EXPECT_LE(o.max_across_mm(), 0.2);
      if (o.along_constrained) {
        EXPECT_LE(o.max_along_mm(), 0.5);
      }
    }
  }
  EXPECT_GE(3 * proceed, cases);
}

// The butt joint from straight-on views (its seam is a gap in one plane: across the seam only
// the plates' edges place it, see docs/view-sweep.md for the views where that fails).
TEST(ViewSweep, ButtJointFromStraightOnViews) {
  for (bool block : {false, true}) {
    const sweep::SweepCase c = make(JointType::butt, block, {45, 0, 90}, 2, 40 + block);
    const sweep::CaseOutcome o = sweep::run_case(c);
    print(c, o);
    EXPECT_EQ(o.coverage(), 1.0);
    EXPECT_LE(o.max_across_mm(), 0.2);
    EXPECT_EQ(o.verdict, "proceed");
  }
}

// The deformed variant with the second plate tilted 2° about the seam is flagged. (Shifted 1 mm
// across the seam it is not yet, on plates whose faces do not fix that direction: the shift then
// fits as a shift of the whole part, and the points go to the real seam. docs/view-sweep.md.)
TEST(ViewSweep, TiltedPlatesAreFlaggedInEveryView) {
  std::uint64_t seed = 100;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner}) {
    for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 90}, sweep::ScanView{65, -30, 90}}) {
      sweep::SweepCase c = make(t, false, v, 2, seed++);
      c.joint.tilt_deg = 2;
      const sweep::CaseOutcome o = sweep::run_case(c);
      print(c, o);
      SCOPED_TRACE(label(c) + ", tilted 2°");
      EXPECT_EQ(o.verdict, "flagged");
      EXPECT_FALSE(o.reasons.empty());
    }
  }
}

// Shifted 1 mm across the seam, a plate is flagged where a face of the rest of the part that
// fixes that direction is seen: the outside corner's locating block (its face towards the seam,
// ~130 of the CAD sample's points: too few to count against the whole sample, but their
// offsets agree to 0.04 mm) lies 1 mm off where the pose follows the shifted plate's large
// outer face. Without the block nothing seen tells a shifted plate from a shifted part (the
// points then go to the real corner, docs/view-sweep.md).
// The joint with its second plate shifted 1 mm across the seam, from one view: run and printed.
std::pair<sweep::SweepCase, sweep::CaseOutcome> run_shifted(JointType type, bool block, sweep::ScanView view,
                                                            std::uint64_t seed) {
  sweep::SweepCase c = make(type, block, view, 2, seed);
  c.joint.shift_mm = 1;
  sweep::CaseOutcome o = sweep::run_case(c);
  print(c, o);
  return {c, std::move(o)};
}

TEST(ViewSweep, AShiftedPlateIsFlaggedByTheBlocksFace) {
  std::uint64_t seed = 300;
  for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 45}, sweep::ScanView{65, -30, 90}}) {
    const auto [c, o] = run_shifted(JointType::outside_corner, true, v, seed++);
    SCOPED_TRACE(label(c) + ", shifted 1 mm");
    EXPECT_EQ(o.verdict, "flagged");
    EXPECT_TRUE(std::any_of(o.reasons.begin(), o.reasons.end(),
                            [](const std::string& r) { return r.find("is not the CAD's shape there") != std::string::npos; }));
  }
}

// A butt joint whose second plate is shifted 1 mm away (the gap 2 mm where the CAD has 1): the
// pose follows that plate's far edge, and the control points, 0.25 mm from the first plate's
// edge on the CAD, land in the real gap, 0.6–0.75 mm past the first plate's last points. They
// are missed with that reason: not welded 1 mm off.
TEST(ViewSweep, AButtJointsShiftedPlateLeavesItsPointsInTheGap) {
  std::uint64_t seed = 320;
  for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, -30, 90}}) {
    const auto [c, o] = run_shifted(JointType::butt, false, v, seed++);
    SCOPED_TRACE(label(c) + ", shifted 1 mm");
    EXPECT_EQ(o.verdict, "flagged");
    EXPECT_TRUE(std::all_of(o.points.begin(), o.points.end(), [](const sweep::PointOutcome& p) {
      return p.missed && p.reason.find("past its points across the seam") != std::string::npos;
    }));
  }
}

// Seen from behind the web, the seam is hidden: every point missed, and the reason says why.
// Two views where the stripe indexing failed until 2026-12-24 (decisions.md): a tee seen from
// 45/+60 with stripes at 45°, where one chance link between two stripes across a depth jump
// rejected 80 % of the points and every control point was missed; and a lap seen from 30/−60,
// whose near end, nearer than the depth range, was decoded as its alias 200 mm behind it (281 of
// 5,622 points). Each decoded point is checked against the stripe the simulator lit its pixel
// with (the placements are the sweep's own: bench_view_sweep --case).
TEST(ViewSweep, StripeIndicesHoldAtDepthJumpsAndPastTheDepthRange) {
  sweep::SweepCase tee = make(JointType::tee, false, {45, 60, 45}, 2, 17);
  tee.offset_deg = 0.5, tee.offset_mm = 1;
  const sweep::CaseOutcome t = sweep::run_case(tee);
  print(tee, t);
  EXPECT_GT(t.decoded_points, 5000u);
  EXPECT_EQ(t.misindexed_points, 0u);
  EXPECT_EQ(t.coverage(), 1.0);
  EXPECT_LE(t.max_across_mm(), 0.2);
  EXPECT_EQ(t.verdict, "proceed");

  sweep::SweepCase lap = make(JointType::lap, false, {30, -60, 90}, 2, 55);
  lap.offset_deg = 2, lap.offset_mm = 5;
  const sweep::CaseOutcome l = sweep::run_case(lap);
  print(lap, l);
  EXPECT_GT(l.decoded_points, 5000u);
  EXPECT_EQ(l.misindexed_points, 0u);
  EXPECT_GE(l.links_dropped, 1);  // the near end's stripe, rejected past the range's edge
}

TEST(ViewSweep, AHiddenSeamIsMissedWithItsReason) {
  const sweep::SweepCase c = make(JointType::tee, false, {45, 180, 90}, 2, 7);
  const sweep::CaseOutcome o = sweep::run_case(c);
  print(c, o);
  EXPECT_EQ(o.verdict, "flagged");
  ASSERT_EQ(o.points.size(), 7u);
  for (const auto& p : o.points) {
    EXPECT_TRUE(p.missed);
    EXPECT_EQ(p.reason, "occluded from the camera");
  }
}

// Two and three views of one part in one job: at least as complete and as accurate as the best
// single view.
TEST(ViewSweep, MoreViewsAreAtLeastAsAccurate) {
  for (JointType t : {JointType::tee, JointType::lap}) {
    const std::vector<sweep::ScanView> views = {{45, 0, 90}, {65, 30, 90}, {65, -30, 90}};
    double best = 1e9;
    for (const auto& v : views) {
      const sweep::SweepCase c = make(t, true, v, 2, 9);
      const auto o = sweep::run_case(c);
      print(c, o);
      if (o.coverage() == 1.0) best = std::min(best, o.max_across_mm());
    }
    for (std::size_t n : {2u, 3u}) {
      sweep::SweepCase c = make(t, true, views[0], 2, 9);
      c.views.assign(views.begin(), views.begin() + static_cast<std::ptrdiff_t>(n));
      const auto o = sweep::run_case(c);
      print(c, o);
      SCOPED_TRACE(label(c));
      EXPECT_EQ(o.coverage(), 1.0);
      EXPECT_LE(o.max_across_mm(), std::max(best, 0.05) + 0.05);
      EXPECT_EQ(o.verdict, "proceed");
    }
  }
}

// Online mode (no CAD): rays aimed at the true seam pick on the scan's own points, with the
// points' grid normals (the scan step's mesh carries them), from views facing the seam and from
// a view turned 30° with stripes at 45°. Where a pick is made it is on the seam; from the turned
// view a pick whose ray finds no surface it can place may be refused (coverage < 1), never
// placed off it.
TEST(ViewSweep, OnlinePicksLandOnTheSeam) {
  std::uint64_t seed = 200;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner, JointType::butt}) {
    for (const sweep::ScanView v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 45}}) {
      sweep::SweepCase c = make(t, false, v, 2, seed++);
      c.online = true;
      const auto o = sweep::run_case(c);
      print(c, o);
      SCOPED_TRACE(label(c));
      EXPECT_GE(o.coverage(), v.stripe_deg == 90 ? 1.0 : 0.7);
      EXPECT_LE(o.max_across_mm(), 0.2);
      EXPECT_LE(o.max_along_mm(), 0.5);
    }
  }
}

// Cases of the sweep's grid (bench_view_sweep, the same seeds and placements) where, until
// 2026-12-23, a pick landed 5–11 mm off the seam: stripes nearly along it (15°) or at 45°, where
// a narrow cylinder about the ray held two stripes, one on each face, in one plane across the
// corner. A pick now takes a corner found at any radius up to 48 mm, a face's crossing only where
// three stripes hold the face: each pick made is on the seam, and some are made.
TEST(ViewSweep, OnlinePicksAreNotPlacedOnAPlaneAcrossTheCorner) {
  // The last two, laps seen head-on and with their block turned 30° (σ 8): a corner of two
  // planes fitted beside the ray, one face's points far from it, put a pick 0.35–0.38 mm off
  // until 2026-12-24.
  for (const OnlineGridCase& g : {OnlineGridCase{JointType::tee, false, {30, 0, 15}, 2, 0.5, 1, 3},
                                  OnlineGridCase{JointType::tee, false, {45, 0, 45}, 2, 0.5, 1, 5},
                                  OnlineGridCase{JointType::lap, false, {45, 0, 90}, 8, 0.5, 1, 70},
                                  OnlineGridCase{JointType::lap, true, {65, 30, 90}, 8, 0.5, 1, 106}}) {
    const sweep::SweepCase c = online_case(g);
    const auto o = sweep::run_case(c);
    print(c, o);
    SCOPED_TRACE(label(c));
    EXPECT_GE(o.coverage(), 0.5);
    EXPECT_LE(o.max_across_mm(), 0.2);
  }
}

// Two laps seen with stripes at 15° where sparse stripes fitted two planes meeting at 25° and 40°
// beside the ray, a corner the part does not have, and a pick was placed on it 1.4 and 3.2 mm off
// the seam until 2026-12-24. A pick's corner now needs faces 45° apart: those picks are refused
// (between such stripes nothing else is there to pick), and every pick made is on the seam.
TEST(ViewSweep, OnlinePicksTakeNoShallowCorner) {
  for (const OnlineGridCase& g : {OnlineGridCase{JointType::lap, false, {30, 0, 15}, 2, 0.5, 1, 69},
                                  OnlineGridCase{JointType::lap, false, {45, -60, 15}, 2, 2, 5, 87}}) {
    const sweep::SweepCase c = online_case(g);
    const auto o = sweep::run_case(c);
    print(c, o);
    SCOPED_TRACE(label(c));
    EXPECT_GT(o.coverage(), 0.0);
    EXPECT_LE(o.max_across_mm(), 0.2);
  }
}

// Cases of the sweep's grid where, until 2026-12-24, seen points were refused: a face's crossing
// was taken only where two radii agreed on it, and where only the widest cylinder (48 mm) held
// a plane the pick was refused. A face's crossing is now taken where the plane holds three
// stripes or more and the crossing is not past their edge (a lap's upper plate beside the lower
// one, here with its block): every seen point is picked, on the seam (coverage 0.43–0.86 before).
TEST(ViewSweep, OnlinePicksCrossAFaceThreeStripesHold) {
  for (const OnlineGridCase& g : {OnlineGridCase{JointType::lap, true, {85, 0, 90}, 8, 2, 5, 112},
                                  OnlineGridCase{JointType::lap, true, {45, 60, 90}, 2, 2, 5, 115},
                                  OnlineGridCase{JointType::outside_corner, false, {65, -30, 15}, 8, 2, 5, 144},
                                  OnlineGridCase{JointType::butt, true, {30, 0, 15}, 8, 2, 5, 234}}) {
    const sweep::SweepCase c = online_case(g);
    const auto o = sweep::run_case(c);
    print(c, o);
    SCOPED_TRACE(label(c));
    EXPECT_EQ(o.coverage(), 1.0);
    EXPECT_LE(o.max_across_mm(), 0.2);
  }
}

}  // namespace
