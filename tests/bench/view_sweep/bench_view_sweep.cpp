// Issue 15's view sweep, every case of its grid through the job's core calls
// (seampath::sweep::run_case), as a markdown table: per view the coverage (control points
// measured), the worst across- and along-seam error of the translated points against where the
// picks' targets really are, the verdict, and the time of the job's steps (pick … verify, the
// decode included, the simulation not). Usage: bench_view_sweep [--quick]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "seampath/sweep/view_sweep.hpp"

namespace {

using namespace seampath;
using workpiece::JointType;

struct Tally {
  int cases = 0, proceed = 0, good = 0;
};

std::string view_text(const std::vector<sweep::ScanView>& views) {
  std::string s;
  for (const auto& v : views) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s%.0f/%+.0f/%.0f", s.empty() ? "" : " + ", v.elevation_deg, v.azimuth_deg, v.stripe_deg);
    s += buf;
  }
  return s;
}

const char* joint_text(const workpiece::JointOptions& j) {
  static char buf[64];
  std::snprintf(buf, sizeof buf, "%s%s", workpiece::to_string(j.type), j.locating_block ? " + block" : "");
  return buf;
}

void row(const sweep::SweepCase& c, const sweep::CaseOutcome& o, const char* what) {
  std::printf("| %s | %s | %s | %.0f | %.1f° %.1f mm | %.2f | %.3f | %.3f%s | %s | %.3f | %.3f | %.0f |\n", what, joint_text(c.joint),
              view_text(c.views).c_str(), c.noise_sigma, c.offset_deg, c.offset_mm, o.coverage(), o.max_across_mm(),
              o.max_along_mm(), o.along_constrained ? "" : " (u)", o.verdict.c_str(), o.global_rmse_mm, o.local_rmse_mm,
              o.job_ms);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<sweep::ScanView> views = quick ? std::vector<sweep::ScanView>{{45, 0, 90}, {65, 30, 45}}
                                                   : std::vector<sweep::ScanView>{{30, 0, 90}, {45, 0, 90}, {65, 30, 90}, {65, -30, 90},
                                                                                  {85, 0, 90}, {45, 60, 90}, {45, -60, 90}, {30, -60, 90}};
  const double stripes[] = {90, 45, 15};
  std::printf("| case | joint | views (elevation/azimuth/stripe °) | noise σ | off nominal | coverage | across mm | along mm | verdict | global RMSE | local RMSE | job ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally single, deformed, multi, online;
  int index = 0;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner, JointType::butt}) {
    for (bool block : {false, true}) {
      double best_single_across = 1e9;
      for (const auto& v0 : views) {
        for (double st : stripes) {
          if (quick && st == 15) continue;
          sweep::SweepCase c;
          c.joint.type = t, c.joint.locating_block = block;
          c.views = {{v0.elevation_deg, v0.azimuth_deg, st}};
          c.noise_sigma = index % 2 ? 8 : 2;
          c.offset_deg = index % 3 == 0 ? 0.5 : 2, c.offset_mm = index % 3 == 0 ? 1 : 5;
          c.seed = static_cast<std::uint64_t>(index + 1);
          ++index;
          const auto o = sweep::run_case(c);
          row(c, o, "view");
          ++single.cases;
          single.proceed += o.verdict == "proceed";
          const bool good = o.coverage() == 1 && o.max_across_mm() <= 0.2 && o.verdict == "proceed" &&
                            (!o.along_constrained || o.max_along_mm() <= 0.5);
          single.good += good;
          if (v0.elevation_deg == 45 && v0.azimuth_deg == 0 && st == 90) best_single_across = o.max_across_mm();
        }
      }
      // The deformed parts from three views.
      for (const auto& v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 45}, sweep::ScanView{65, -30, 90}}) {
        for (int d = 0; d < 2; ++d) {
          sweep::SweepCase c;
          c.joint.type = t, c.joint.locating_block = block;
          (d == 0 ? c.joint.shift_mm : c.joint.tilt_deg) = d == 0 ? 1 : 2;
          c.views = {v};
          c.seed = static_cast<std::uint64_t>(1000 + index++);
          const auto o = sweep::run_case(c);
          row(c, o, d == 0 ? "shifted 1 mm" : "tilted 2°");
          ++deformed.cases;
          deformed.good += o.verdict == "flagged";
        }
      }
      // Two and three views of one part in one job, against the first view alone.
      {
        sweep::SweepCase c;
        c.joint.type = t, c.joint.locating_block = block;
        c.seed = static_cast<std::uint64_t>(2000 + index++);
        c.views = {{45, 0, 90}};
        const auto one = sweep::run_case(c);
        row(c, one, "1 view");
        for (std::size_t n : {2u, 3u}) {
          c.views = {{45, 0, 90}, {65, 30, 45}, {65, -30, 45}};
          c.views.resize(n);
          const auto o = sweep::run_case(c);
          row(c, o, n == 2 ? "2 views" : "3 views");
          ++multi.cases;
          multi.good += o.coverage() >= one.coverage() && o.max_across_mm() <= one.max_across_mm() + 0.05;
        }
      }
      // Online mode: rays at the true seam, picked on the scan's points.
      for (const auto& v : {sweep::ScanView{45, 0, 90}, sweep::ScanView{65, 30, 45}}) {
        sweep::SweepCase c;
        c.joint.type = t, c.joint.locating_block = block;
        c.online = true;
        c.views = {v};
        c.seed = static_cast<std::uint64_t>(3000 + index++);
        const auto o = sweep::run_case(c);
        row(c, o, "online");
        ++online.cases;
        online.good += o.coverage() == 1 && o.max_across_mm() <= 0.2 && o.max_along_mm() <= 0.5;
      }
      (void)best_single_across;
    }
  }
  std::printf("\nsingle views: %d cases, %d proceed, %d meet every criterion of issue 15 (all points measured, "
              "across ≤ 0.2 mm, along ≤ 0.5 mm where constrained, proceed)\n",
              single.cases, single.proceed, single.good);
  std::printf("deformed parts: %d cases, %d flagged\n", deformed.cases, deformed.good);
  std::printf("multi-view jobs: %d cases, %d at least as complete and as accurate across the seam as the first view alone\n",
              multi.cases, multi.good);
  std::printf("online picks: %d cases, %d with every pick within 0.2 mm across and 0.5 mm along the true seam\n",
              online.cases, online.good);
  return 0;
}
