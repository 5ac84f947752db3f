// bench_registration_icp: seampath's ICP against PCL 1.13 and Open3D 0.16 on the same clouds,
// the same initial pose and the same correspondence gate (issue 5), side by side in one run.
// For each method and iteration budget k the whole call runs (tree build included) with every
// convergence test off, so each row is k real iterations: the time per iteration comes from the
// difference of the longest and the shortest budget, and "to target" is the shortest budget whose
// pose error is within the target (rotation and translation at the part's centroid).
//   bench_registration_icp [--quick] [--data DIR]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "icp_peers.hpp"

namespace seampath::bench {
std::vector<IcpPeer> pcl_icp_peers();
std::vector<IcpPeer> seampath_icp_peers();
#ifdef SEAMPATH_BENCH_OPEN3D
std::vector<IcpPeer> open3d_icp_peers();
#endif
}  // namespace seampath::bench

using namespace seampath::bench;

namespace {

struct Target {
  double deg, mm;
};

void run_scene(const IcpScene& scene, const std::vector<IcpPeer>& peers, const std::vector<int>& budgets, Target target) {
  std::printf("\n## %s\n%zu CAD points, %zu scan points, gate %.0f mm; initial error %.2f° %.2f mm; target %.3f° %.3f mm\n\n",
              scene.name.c_str(), scene.cad_sample.points.size(), scene.scan.points.size(),
              scene.max_correspondence_mm, pose_error(scene, scene.initial).deg, pose_error(scene, scene.initial).mm,
              target.deg, target.mm);
  std::printf("| method | threads | ms/iteration | error after %d it. (° / mm) | to target: iterations, wall ms |\n|---|---|---|---|---|\n",
              budgets.back());
  IcpProblem pb{&scene.cad_sample, &scene.scan, scene.initial, scene.max_correspondence_mm};
  for (const IcpPeer& peer : peers) {
    for (int threads : {1, 2}) {
      if (threads == 2 && !peer.multithreaded) continue;
      std::vector<IcpRun> runs;
      int reached = -1;
      for (int k : budgets) {
        runs.push_back(peer.run(pb, k, threads));
        const PoseError e = pose_error(scene, runs.back().T);
        if (reached < 0 && e.deg <= target.deg && e.mm <= target.mm) reached = int(runs.size()) - 1;
      }
      const double per_it = (runs.back().ms - runs.front().ms) / double(budgets.back() - budgets.front());
      const PoseError last = pose_error(scene, runs.back().T);
      char to_target[64] = "not reached";
      if (reached >= 0) std::snprintf(to_target, sizeof to_target, "%d, %.0f ms", budgets[std::size_t(reached)], runs[std::size_t(reached)].ms);
      std::printf("| %s | %d | %.1f | %.4f / %.4f | %s |\n", peer.name.c_str(), threads, per_it, last.deg, last.mm, to_target);
      std::fflush(stdout);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = SEAMPATH_DATA_DIR;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
  }
  std::vector<IcpPeer> peers = seampath_icp_peers();
  for (auto& p : pcl_icp_peers()) peers.push_back(p);
#ifdef SEAMPATH_BENCH_OPEN3D
  for (auto& p : open3d_icp_peers()) peers.push_back(p);
#endif
  const std::vector<int> budgets = quick ? std::vector<int>{1, 5, 10} : std::vector<int>{1, 2, 5, 10, 20, 40};
  const Target target{0.05, 0.05};
  run_scene(bunny_pair(data), peers, budgets, target);
  const IcpScene tee = quick ? tee_on_table(data, 20000, 400, 400) : tee_on_table(data, 100000, 1000, 1000);
  run_scene(tee, peers, budgets, target);
  return 0;
}
