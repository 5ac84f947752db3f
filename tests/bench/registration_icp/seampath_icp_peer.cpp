// seampath's own ICP (services/registration/core) behind the peers' interface: the scan surface
// (k-d tree + local planes) is built inside the timed call, as PCL and Open3D build their trees.
#include <chrono>
#include <stdexcept>

#include "icp_peers.hpp"
#include "seampath/registration/icp.hpp"
#include "seampath/registration/scan_surface.hpp"

namespace seampath::bench {
namespace {

template <registration::IcpMethod method>
IcpRun run(const IcpProblem& pb, int iterations, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  auto surface = registration::ScanSurface::from_cloud(*pb.target);  // the k-d tree build is single-threaded
  if (!surface) throw std::runtime_error("scan surface: " + surface.error().message);
  registration::IcpOptions o;
  o.method = method;
  o.max_iterations = iterations;
  o.max_correspondence_mm = pb.max_correspondence_mm;
  o.rotation_epsilon_deg = 0, o.translation_epsilon_mm = 0, o.relative_rmse_epsilon = 0;  // the full budget
  o.threads = unsigned(threads);
  auto result = registration::register_icp(*pb.source, *surface, pb.initial, o);
  if (!result) throw std::runtime_error("icp: " + result.error().message);
  IcpRun r;
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.T = result->T_scan_cad;
  r.iterations = result->iterations;
  return r;
}

}  // namespace

std::vector<IcpPeer> seampath_icp_peers() {
  return {{"seampath point_to_plane", true, &run<registration::IcpMethod::point_to_plane>},
          {"seampath symmetric", true, &run<registration::IcpMethod::symmetric>},
          {"seampath point_to_point", true, &run<registration::IcpMethod::point_to_point>}};
}

}  // namespace seampath::bench
