// The view sweep's one case: the job's core calls in the job's order (see view_sweep.hpp).
#include "seampath/sweep/view_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "seampath/cad/picking.hpp"
#include "seampath/cad/point_visibility.hpp"
#include "seampath/cad/visible_surface.hpp"
#include "seampath/path/tool_frames.hpp"
#include "seampath/registration/verify.hpp"
#include "seampath/scan/cloud_merge.hpp"
#include "seampath/scan/simulator.hpp"
#include "seampath/scan/stripe_decoder.hpp"

namespace seampath::sweep {
namespace {

using geom::Vec3;
using Clock = std::chrono::steady_clock;

double rad(double deg) { return deg * M_PI / 180; }

// The camera of the scanner frame S (DESIGN.md §4) as a pinhole view in the base frame.
cad::PerspectiveView camera_view(const Eigen::Isometry3d& T_base_S, const scan::Calibration& c) {
  Eigen::Matrix3d R;
  R.col(0) = Vec3(0, 1, 0), R.col(1) = Vec3(0, 0, -1), R.col(2) = Vec3(-1, 0, 0);
  Eigen::Isometry3d T_S_cam = Eigen::Isometry3d::Identity();
  T_S_cam.linear() = R, T_S_cam.translation() = Vec3(c.Dp, 0, c.Ds);
  cad::PerspectiveView v;
  v.pose = geom::Pose::from_isometry(T_base_S * T_S_cam);
  v.fx = v.fy = 1 / c.P, v.cx = c.h0, v.cy = c.v0, v.width = c.width, v.height = c.height;
  // The scanner sees nothing outside its working depth range (d = Dp − x is the camera's z).
  v.near_mm = c.depth_range_mm[0], v.far_mm = c.depth_range_mm[1];
  return v;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v(g(rng), g(rng), g(rng));
  return v.norm() > 1e-9 ? v.normalized() : Vec3::UnitX();
}

}  // namespace

double CaseOutcome::coverage() const {
  if (points.empty()) return 0;
  const auto measured = std::count_if(points.begin(), points.end(), [](const PointOutcome& p) { return !p.missed; });
  return static_cast<double>(measured) / static_cast<double>(points.size());
}
double CaseOutcome::max_across_mm() const {
  double m = 0;
  for (const auto& p : points)
    if (!p.missed) m = std::max(m, p.across_mm);
  return m;
}
std::size_t CaseOutcome::seen() const {
  return static_cast<std::size_t>(std::count_if(points.begin(), points.end(), [](const PointOutcome& p) { return p.seen; }));
}
bool CaseOutcome::seen_mismatch() const {
  return std::any_of(points.begin(), points.end(), [](const PointOutcome& p) { return p.missed == p.seen; });
}
bool CaseOutcome::measured_where_seen(double across_mm, double along_mm) const {
  return !points.empty() && !seen_mismatch() && std::all_of(points.begin(), points.end(), [&](const PointOutcome& p) {
    return p.missed || (p.across_mm <= across_mm && (!along_constrained || std::abs(p.along_mm) <= along_mm));
  });
}
double CaseOutcome::max_along_mm() const {
  double m = 0;
  for (const auto& p : points)
    if (!p.missed) m = std::max(m, std::abs(p.along_mm));
  return m;
}

scan::Calibration sweep_calibration() {
  scan::Calibration c;
  c.Ds = 50, c.Dp = 600, c.W = 20, c.P = 1.0 / 2000;
  c.width = 1280, c.height = 1024;
  c.v0 = 0.5 * (c.height - 1), c.h0 = 0.5 * (c.width - 1);
  c.n_min = -8, c.n_max = 14;
  c.depth_range_mm = {505, 700};
  return c;
}

Eigen::Isometry3d scanner_pose(const workpiece::Joint& joint, const workpiece::JointOptions& options,
                               const Eigen::Isometry3d& T_base_part, const ScanView& view,
                               const scan::Calibration& c) {
  const Eigen::Matrix3d R_part = T_base_part.linear();
  const Vec3 seam = R_part * Vec3::UnitX(), up = R_part * Vec3::UnitZ(), open = R_part * joint.open_side;
  const double e = rad(view.elevation_deg), a = rad(view.azimuth_deg);
  // S's +x points from the part to the scanner (both centres look along −x).
  const Vec3 x = (std::cos(e) * (std::cos(a) * open + std::sin(a) * seam) + std::sin(e) * up).normalized();
  Vec3 s = seam - seam.dot(x) * x;
  s = s.norm() > 1e-6 ? s.normalized() : up.cross(x).normalized();
  const Vec3 w = x.cross(s);
  // Stripes run along S's y: at stripe_deg to the seam's image.
  const Vec3 y = (std::cos(rad(view.stripe_deg)) * s + std::sin(rad(view.stripe_deg)) * w).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x, T.linear().col(1) = y, T.linear().col(2) = x.cross(y);
  // The seam's middle on the camera's axis, in the middle of the depth range.
  const Vec3 target = T_base_part * (joint.seam_origin + 0.5 * options.length * Vec3::UnitX());
  const double d0 = 0.5 * (c.depth_range_mm[0] + c.depth_range_mm[1]);
  T.translation() = target - T.linear() * Vec3(c.Dp - d0, 0, c.Ds);
  return T;
}

CaseOutcome run_case(const SweepCase& sc) {
  CaseOutcome out;
  const scan::Calibration calib = sweep_calibration();
  workpiece::JointOptions nominal_options = sc.joint;
  nominal_options.shift_mm = 0, nominal_options.tilt_deg = 0;
  const workpiece::Joint nominal = workpiece::make_joint(nominal_options);
  const workpiece::Joint real = workpiece::make_joint(sc.joint);

  // The CAD's nominal placement in the cell, and where the part really lies.
  const Eigen::Isometry3d T_nominal = Eigen::Translation3d(700, -50, 0) * Eigen::AngleAxisd(rad(25), Vec3::UnitZ());
  std::mt19937_64 rng(sc.seed);
  const Vec3 mid = T_nominal * (nominal.seam_origin + 0.5 * sc.joint.length * Vec3::UnitX());
  Eigen::Isometry3d delta = Eigen::Translation3d(mid) * Eigen::AngleAxisd(rad(sc.offset_deg), random_unit(rng)) *
                            Eigen::Translation3d(-mid);
  delta.pretranslate(sc.offset_mm * random_unit(rng));
  const Eigen::Isometry3d T_true = delta * T_nominal;

  // Pick rays along the approach direction onto the nominal targets (online: the true ones).
  const Eigen::Isometry3d& T_pick = sc.online ? T_true : T_nominal;
  std::vector<raycast::Ray> rays;
  std::vector<Vec3> truth;
  const Vec3 out_dir = T_pick.linear() * nominal.approach_out;
  for (int k = 0; k < sc.control_points; ++k) {
    const double x = 30 + (sc.joint.length - 60) * k / std::max(1, sc.control_points - 1);
    const Vec3 target = workpiece::pick_target(nominal, nominal_options, x);
    rays.push_back({T_pick * target + 60 * out_dir, -out_dir});
    truth.push_back(T_true * target);
  }

  // Scans of the real part.
  std::vector<Eigen::Isometry3d> T_base_S;
  std::vector<scan::DecodedScan> decoded;
  for (std::size_t v = 0; v < sc.views.size(); ++v) {
    T_base_S.push_back(scanner_pose(nominal, nominal_options, T_nominal, sc.views[v], calib));
    scan::SimulationOptions so;
    so.noise_sigma = sc.noise_sigma, so.seed = sc.seed * 31 + v, so.threads = 0;
    so.T_S_mesh = T_base_S.back().inverse() * T_true;
    const scan::SimulatedScan sim = scan::simulate(real.mesh, calib, so);
    const auto t0 = Clock::now();
    auto dec = scan::decode(scan::GreyImage::from_u8(sim.width, sim.height, sim.image), calib);
    out.job_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!dec) {
      out.failure += "view " + std::to_string(v) + ": " + dec.error().message + "; ";
      decoded.emplace_back();
      continue;
    }
    for (const auto& p : dec->points) {
      const Vec3& truth_S = sim.point_S[sim.index(int(std::lround(p.row)), p.col)];
      if (std::isfinite(truth_S.x()) && std::lround(scan::project(calib, truth_S).n) != p.stripe) ++out.misindexed_points;
    }
    out.links_dropped += dec->links_dropped;
    decoded.push_back(std::move(*dec));
  }
  // The truth's visibility of each target: ray casts on the real part at its true pose from each
  // scanner's camera and projector (online: the first view, whose scan is picked on).
  std::vector<bool> seen(truth.size(), false);
  {
    const geom::TriangleMesh real_mesh = geom::transformed(real.mesh, T_true);
    const raycast::RayScene real_scene(real_mesh);
    const Vec3 out_true = T_true.linear() * nominal.approach_out;
    std::vector<cad::ControlPointSight> sights;
    for (const Vec3& t : truth) sights.push_back({t, t + 10 * out_true});
    for (std::size_t v = 0; v < (sc.online ? 1 : T_base_S.size()); ++v) {
      cad::VisibilityOptions vis;
      vis.view = camera_view(T_base_S[v], calib);
      vis.second_centre = T_base_S[v] * Vec3(calib.Dp, 0, 0);
      const auto states = cad::point_visibility(real_scene, vis, sights);
      for (std::size_t k = 0; states && k < seen.size(); ++k) seen[k] = seen[k] || (*states)[k] == cad::PointState::visible;
    }
  }
  const auto t0 = Clock::now();
  // The job's scan step outputs: the cloud (with grid normals) and the grid mesh, in the base frame.
  std::vector<geom::PointCloud> clouds;
  geom::TriangleMesh first_mesh;
  for (std::size_t v = 0; v < decoded.size(); ++v) {
    geom::PointCloud c;
    for (const auto& p : decoded[v].points) c.points.push_back(p.p_S);
    c.normals = scan::grid_normals(decoded[v], calib);
    clouds.push_back(geom::transformed(std::move(c), T_base_S[v]));
    out.decoded_points += decoded[v].points.size();
    if (v == 0) first_mesh = geom::transformed(scan::grid_mesh(decoded[v], calib), T_base_S[v]);
  }
  auto finish = [&](const char* failure) {
    out.verdict = "failed", out.failure += failure;
    out.job_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  };

  if (sc.online) {
    // Online mode picks on the scan itself (the job's load_scan_mesh: the first scan's mesh),
    // on the surface its points give (the cad path step with surface "points").
    if (first_mesh.vertices.empty()) return finish("the scan has no points");
    const geom::Aabb box = first_mesh.bbox();
    // The scan step's mesh carries its points' grid normals, and cad's picking on points takes
    // those (mesh_cache.cpp); the triangles' normals only where a file has none.
    const cloud::PointProbe probe(first_mesh.vertices, clouds[0].normals);
    const std::vector<cad::Pick> picks = cad::pick_on_points(probe, box, rays);
    for (std::size_t k = 0; k < picks.size(); ++k) {
      PointOutcome po;
      po.missed = !picks[k].hit;
      if (po.missed) po.reason = "the ray meets no surface of the scan's points";
      const Vec3 seam = T_true.linear() * Vec3::UnitX(), e = picks[k].p2 - truth[k];
      po.along_mm = e.dot(seam), po.across_mm = (e - po.along_mm * seam).norm();
      po.seen = seen[k];
      out.points.push_back(po);
    }
    out.verdict = "online";
    out.job_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  }

  // The surface the job measures on: one view's cloud, or the merge step's.
  std::optional<registration::ScanSurface> surface;
  if (sc.views.size() == 1) {
    auto s = registration::ScanSurface::from_cloud(clouds[0]);
    if (!s) return finish("the scan is too small");
    surface = std::move(*s);
  } else {
    std::vector<scan::Patch> patches;
    for (auto& c : clouds) patches.push_back({std::move(c), Eigen::Isometry3d::Identity()});
    scan::MergeOptions mo;
    mo.voxel_mm = 0;  // the job's merge of stripe scans: every view's points as decoded
    scan::MergeResult merged = scan::merge(patches, mo);
    auto s = registration::ScanSurface::from_cloud(std::move(merged.cloud));
    if (!s) return finish("the merged scan is too small");
    surface = std::move(*s);
  }

  const geom::TriangleMesh cad = geom::transformed(nominal.mesh, T_nominal);
  const raycast::RayScene scene(cad);
  std::vector<path::ControlPointInput> inputs;
  for (const cad::Pick& p : cad::pick(scene, cad, rays)) {
    if (!p.hit) return finish("a pick ray missed the CAD");
    inputs.push_back({p.p1, p.p2});
  }
  auto frames = path::build_path(inputs, {});
  if (!frames) return finish("no path");
  // The job's visible step: the union of every scanner's view (camera + projector), grazing
  // surface included as the job's is, and each control point's visibility.
  cad::VisibilityOptions vis;
  vis.view = camera_view(T_base_S[0], calib);
  vis.second_centre = T_base_S[0] * Vec3(calib.Dp, 0, 0);
  for (std::size_t v = 1; v < T_base_S.size(); ++v)
    vis.more_views.push_back({camera_view(T_base_S[v], calib), T_base_S[v] * Vec3(calib.Dp, 0, 0)});
  vis.max_points = 20000;
  auto visible = cad::sample_visible_surface(scene, cad, vis);
  if (!visible) return finish("nothing visible");
  std::vector<cad::ControlPointSight> sights;
  for (const auto& in : inputs) sights.push_back({in.p2, in.p1});
  auto sight = cad::point_visibility(scene, vis, sights);
  if (!sight) return finish("point visibility failed");

  registration::VerifyOptions vo;  // the job's defaults: thresholds 0.5 / 0.5
  vo.verdict.global_rmse_mm = 0.5, vo.verdict.local_rmse_mm = 0.5;
  for (const cad::PointState st : *sight) vo.control_point_visibility.emplace_back(cad::to_string(st));
  auto result = registration::verify(visible->samples, *surface, *frames, Eigen::Isometry3d::Identity(), vo);
  out.job_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (!result) return finish("verify refused its input");
  const auto& r = *result;
  out.verdict = registration::to_string(r.verdict.verdict);
  out.global_rmse_mm = r.verdict.global_rmse_mm, out.local_rmse_mm = r.verdict.local_rmse_mm;
  for (const auto& reason : r.verdict.reasons) out.reasons.push_back(reason.message);
  const Vec3 seam = T_true.linear() * Vec3::UnitX();
  for (const auto& w : r.icp.conditioning.weak)
    if (w.translation && std::abs(w.axis.dot(seam)) > 0.9) out.along_constrained = false;
  for (const auto& w : r.icp.warnings) out.notes.push_back(w);
  const auto err = registration::pose_difference(r.icp.T_scan_cad * T_nominal, T_true);
  out.pose_error_deg = err[0], out.pose_error_mm = err[1];
  out.icp_iterations = r.icp.iterations, out.icp_stop = r.icp.stop_message;
  {
    const auto& g = r.residuals;
    char buf[200];
    std::snprintf(buf, sizeof buf, "residuals: rmse %.3f mean %.3f median %.3f p95 %.3f max %.3f mm, %zu used, %zu excluded",
                  g.stats.rmse_mm, g.stats.mean_mm, g.stats.median_mm, g.stats.p95_mm, g.stats.max_mm, g.used, g.excluded);
    out.residuals = buf;
  }
  for (std::size_t k = 0; k < r.control_points.size(); ++k) {
    const auto& cp = r.control_points[k];
    PointOutcome po;
    po.missed = cp.missed, po.reason = cp.miss_reason, po.uncertainty_mm = cp.uncertainty_mm;
    char how[96];
    std::snprintf(how, sizeof how, "%s offset %+.2f lateral %.2f normal %.0f° from u", cp.on_model_faces ? "model faces" : cp.on_seam ? "seam" : "plane",
                  cp.offset_mm, cp.lateral_mm, std::acos(std::clamp(-cp.surface_normal.dot(cp.u), -1.0, 1.0)) * 180 / M_PI);
    po.how = how;
    const Vec3 e = cp.translated - truth[k];
    po.along_mm = e.dot(seam), po.across_mm = (e - po.along_mm * seam).norm();
    po.seen = seen[k];
    out.points.push_back(po);
  }
  return out;
}

}  // namespace seampath::sweep
