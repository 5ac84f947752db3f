// Issue 15's view sweep, every case of its grid through the job's core calls
// (seampath::sweep::run_case), as a markdown table: per view the coverage (control points
// measured), the worst across- and along-seam error of the translated points against where the
// picks' targets really are, the verdict, and the time of the job's steps (pick … verify, the
// decode included, the simulation not). Usage: bench_view_sweep [--quick]
//   or bench_view_sweep --case JOINT BLOCK ELEVATION AZIMUTH STRIPE SIGMA DEG MM SEED [shift|tilt|online]
//   (ELEVATION e/a/s+e/a/s… for several views)
//   for one case with every control point's outcome (JOINT tee|lap|outside_corner|butt, BLOCK 0|1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// seen: the control points the truth sees, of all; "!" where a point seen was missed or one
// unseen was measured.
void row(const sweep::SweepCase& c, const sweep::CaseOutcome& o, const char* what) {
  std::printf("| %s | %s | %s | %.0f | %.1f° %.1f mm | %zu/%zu%s | %.2f | %.3f | %.3f%s | %s | %.3f | %.3f | %.0f |\n", what,
              joint_text(c.joint), view_text(c.views).c_str(), c.noise_sigma, c.offset_deg, c.offset_mm, o.seen(),
              o.points.size(), o.seen_mismatch() ? "!" : "", o.coverage(), o.max_across_mm(),
              o.max_along_mm(), o.along_constrained ? "" : " (u)", o.verdict.c_str(), o.global_rmse_mm, o.local_rmse_mm,
              o.job_ms);
}

}  // namespace

// One case in full: every control point, the verdict's reasons and notes, the pose error.
int one_case(char** a, int n) {
  sweep::SweepCase c;
  const std::string joint = a[0];
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner, JointType::butt})
    if (joint == workpiece::to_string(t)) c.joint.type = t;
  c.joint.locating_block = std::atoi(a[1]) != 0;
  c.views = {{std::atof(a[2]), std::atof(a[3]), std::atof(a[4])}};
  // More views: ELEVATION as "e/a/s+e/a/s…" (AZIMUTH and STRIPE then ignored).
  if (std::strchr(a[2], '/')) {
    c.views.clear();
    for (const char* s = a[2]; *s;) {
      sweep::ScanView v;
      if (std::sscanf(s, "%lf/%lf/%lf", &v.elevation_deg, &v.azimuth_deg, &v.stripe_deg) != 3) break;
      c.views.push_back(v);
      const char* plus = std::strchr(s, '+');
      if (!plus) break;
      s = plus + 1;
    }
  }
  c.noise_sigma = std::atof(a[5]), c.offset_deg = std::atof(a[6]), c.offset_mm = std::atof(a[7]);
  c.seed = std::strtoull(a[8], nullptr, 10);
  if (n > 9 && std::strcmp(a[9], "online") == 0) c.online = true;
  else if (n > 9) (std::strcmp(a[9], "shift") == 0 ? c.joint.shift_mm : c.joint.tilt_deg) = std::strcmp(a[9], "shift") == 0 ? 1 : 2;
  const auto o = sweep::run_case(c);
  row(c, o, "case");
  std::printf("decoded %zu points (%zu with the wrong stripe index, %d links dropped); pose error %.4f° %.4f mm; ICP %d "
              "iterations, %s; %s\n", o.decoded_points, o.misindexed_points, o.links_dropped, o.pose_error_deg,
              o.pose_error_mm, o.icp_iterations, o.icp_stop.c_str(), o.failure.c_str());
  std::printf("%s\n", o.residuals.c_str());
  for (std::size_t k = 0; k < o.points.size(); ++k)
    std::printf("  cp %zu (%s): %s across %.3f (1σ %.3f) along %+.3f %s %s\n", k, o.points[k].seen ? "seen" : "unseen",
                o.points[k].missed ? "missed" : "measured",
                o.points[k].across_mm, o.points[k].uncertainty_mm, o.points[k].along_mm, o.points[k].how.c_str(),
                o.points[k].reason.c_str());
  for (const auto& r : o.reasons) std::printf("  reason: %s\n", r.c_str());
  for (const auto& r : o.notes) std::printf("  note: %s\n", r.c_str());
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 11 && std::strcmp(argv[1], "--case") == 0) return one_case(argv + 2, argc - 2);
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<sweep::ScanView> views = quick ? std::vector<sweep::ScanView>{{45, 0, 90}, {65, 30, 45}}
                                                   : std::vector<sweep::ScanView>{{30, 0, 90}, {45, 0, 90}, {65, 30, 90}, {65, -30, 90},
                                                                                  {85, 0, 90}, {45, 60, 90}, {45, -60, 90}, {30, -60, 90}};
  const double stripes[] = {90, 45, 15};
  std::printf("| case | joint | views (elevation/azimuth/stripe °) | noise σ | off nominal | seen | coverage | across mm | along mm | verdict | global RMSE | local RMSE | job ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally single, deformed, multi, online;
  std::size_t decoded_points = 0, misindexed_points = 0;  // single views, against the simulator's stripe at each pixel
  int links_dropped = 0;
  std::vector<double> z[2];  // measured points, single views, stripes across: across error / the method's 1σ, σ 2 and 8
  int index = 0, group = -1;
  for (JointType t : {JointType::tee, JointType::lap, JointType::outside_corner, JointType::butt}) {
    for (bool block : {false, true}) {
      ++group;
      double best_single_across = 1e9;
      for (const auto& v0 : views) {
        for (double st : stripes) {
          if (quick && st == 15) continue;
          sweep::SweepCase c;
          c.joint.type = t, c.joint.locating_block = block;
          c.views = {{v0.elevation_deg, v0.azimuth_deg, st}};
          c.noise_sigma = index % 2 ? 8 : 2;
          // The placement alternates over pairs of views and from joint to joint (the noise from
          // case to case), so every stripe angle and noise level meets both placements.
          const auto view_index = static_cast<int>(&v0 - views.data());
          const bool far = (view_index / 2 + group) % 2 == 1;
          c.offset_deg = far ? 2 : 0.5, c.offset_mm = far ? 5 : 1;
          c.seed = static_cast<std::uint64_t>(index + 1);
          ++index;
          const auto o = sweep::run_case(c);
          row(c, o, "view");
          ++single.cases;
          decoded_points += o.decoded_points, misindexed_points += o.misindexed_points, links_dropped += o.links_dropped;
          single.proceed += o.verdict == "proceed";
          // Every point seen measured within the bounds, every point unseen missed; proceed
          // where every point is seen.
          const bool good = o.measured_where_seen(0.2, 0.5) && (o.verdict == "proceed" || o.seen() < o.points.size());
          single.good += good;
          for (const auto& p : o.points)
            if (!p.missed && p.uncertainty_mm > 0 && st == 90) z[c.noise_sigma > 4].push_back(p.across_mm / p.uncertainty_mm);
          // The same scan picked online: rays at the true seam, on the scan's points alone.
          c.online = true;
          const auto on = sweep::run_case(c);
          row(c, on, "online");
          ++online.cases;
          online.good += on.measured_where_seen(0.2, 0.5);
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
      index += 2;  // the seeds of the two online cases this grid had until 2026-12-23: the grid stays as it was
      (void)best_single_across;
    }
  }
  std::printf("\nsingle views: %d cases, %d proceed, %d meet every criterion of issue 15 (all points measured, "
              "where the truth sees them and missed where not, across ≤ 0.2 mm, along ≤ 0.5 mm where constrained, "
              "proceed where every point is seen)\n",
              single.cases, single.proceed, single.good);
  std::printf("decoded points, single views: %zu, of them with the wrong stripe index %zu; links between stripe "
              "segments dropped as contradictions: %d\n", decoded_points, misindexed_points, links_dropped);
  for (int k = 0; k < 2; ++k) {
    std::sort(z[k].begin(), z[k].end());
    auto pct = [&](double q) {
      return z[k].empty() ? 0.0 : z[k][std::min(z[k].size() - 1, static_cast<std::size_t>(q * static_cast<double>(z[k].size())))];
    };
    std::printf("measured points, single views, stripes at 90°, noise σ %d: %zu; across error / the method's 1σ: median %.2f, "
                "90%% %.2f, 95%% %.2f\n", k ? 8 : 2, z[k].size(), pct(0.5), pct(0.9), pct(0.95));
  }
  std::printf("deformed parts: %d cases, %d flagged\n", deformed.cases, deformed.good);
  std::printf("multi-view jobs: %d cases, %d at least as complete and as accurate across the seam as the first view alone\n",
              multi.cases, multi.good);
  std::printf("online picks: %d cases, %d with every pick made where the truth sees the seam, refused where not, "
              "within 0.2 mm across and 0.5 mm along the true seam\n",
              online.cases, online.good);
  return 0;
}
