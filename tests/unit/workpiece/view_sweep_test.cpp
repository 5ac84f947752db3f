// Issue 15: the method beyond its sample's one view. Corners of the sweep's grid (every joint,
// with and without a locating block; low, steep and turned views; stripes across, oblique and
// nearly along the seam; both noise levels), each through the job's core calls
// (seampath::sweep::run_case). Truth: the pick targets moved by the known true pose.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "seampath/sweep/view_sweep.hpp"

namespace {

using namespace seampath;
using workpiece::JointType;

void print(const char* label, const sweep::CaseOutcome& o) {
  std::printf("%-44s %-8s cover %.2f across %.3f along %.3f global %.3f local %.3f pose %.3f° %.3f mm  %zu pts %.0f ms%s\n",
              label, o.verdict.c_str(), o.coverage(), o.max_across_mm(), o.max_along_mm(), o.global_rmse_mm,
              o.local_rmse_mm, o.pose_error_deg, o.pose_error_mm, o.decoded_points, o.job_ms,
              o.along_constrained ? "" : " [along unconstrained]");
  for (const auto& r : o.reasons) std::printf("    reason: %s\n", r.c_str());
  if (!o.failure.empty()) std::printf("    failure: %s\n", o.failure.c_str());
  for (std::size_t k = 0; k < o.points.size(); ++k)
    if (o.points[k].missed) std::printf("    point %zu missed: %s\n", k, o.points[k].reason.c_str());
}

sweep::SweepCase base_case(JointType type, bool block, double elevation, double azimuth, double stripe) {
  sweep::SweepCase c;
  c.joint.type = type, c.joint.locating_block = block;
  c.views = {{elevation, azimuth, stripe}};
  return c;
}

TEST(ViewSweep, Explore) {
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner, JointType::butt}) {
    for (bool block : {false, true}) {
      for (auto v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 90}, sweep::ScanView{30, -60, 45},
                     sweep::ScanView{85, 0, 15}}) {
        sweep::SweepCase c = base_case(t, block, v.elevation_deg, v.azimuth_deg, v.stripe_deg);
        c.offset_deg = 1.7, c.offset_mm = 3.8;
        char label[128];
        std::snprintf(label, sizeof label, "%s%s e%.0f a%.0f s%.0f", workpiece::to_string(t), block ? "+block" : "",
                      v.elevation_deg, v.azimuth_deg, v.stripe_deg);
        print(label, sweep::run_case(c));
      }
    }
  }
}

}  // namespace
namespace {
TEST(ViewSweep, One) {
  const char* e = std::getenv("SWEEP_CASE");
  if (!e) GTEST_SKIP();
  int type = 0, block = 0;
  double el = 45, az = 0, st = 90;
  std::sscanf(e, "%d %d %lf %lf %lf", &type, &block, &el, &az, &st);
  sweep::SweepCase c = base_case(static_cast<JointType>(type), block, el, az, st);
  c.offset_deg = 1.7, c.offset_mm = 3.8;
  print("one", sweep::run_case(c));
}
}  // namespace
