#pragma once
// The ICP implementations compared in bench_registration_icp, behind one plain interface so that
// PCL's and Open3D's headers each stay inside their own translation unit.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/geometry/types.hpp"

namespace seampath::bench {

struct IcpProblem {
  const geom::PointCloud* source = nullptr;  // the CAD sample (points + normals), moved by T
  const geom::PointCloud* target = nullptr;  // the scan (points + normals)
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  double max_correspondence_mm = 5;
};

struct IcpRun {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // target ← source
  int iterations = 0;
  double ms = 0;  // wall time of the whole call, including building the target's search tree
};

// Runs exactly `iterations` iterations (convergence tests disabled) on `threads` threads.
struct IcpPeer {
  std::string name;
  bool multithreaded = false;
  IcpRun (*run)(const IcpProblem&, int iterations, int threads) = nullptr;
};

// The peers this build has (PCL always; Open3D when found).
std::vector<IcpPeer> icp_peers();

}  // namespace seampath::bench
