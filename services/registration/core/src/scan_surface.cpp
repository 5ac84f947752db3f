// ScanSurface: k-d tree (nanoflann) over the scan points, local planes (cloud) or the mesh's
// triangles (Embree, in surface_mesh.cpp), and the point-to-surface query of every later step.
#include "seampath/registration/scan_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <exception>
#include <numeric>
#include <string>
#include <thread>

#include <Eigen/Eigenvalues>

#include "surface_impl.hpp"
#include "validation.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// Below this ratio of the middle to the largest PCA eigenvalue the neighbours lie on a line
// (one stripe of a stripe scan) and their "plane" is any plane through that line: its normal
// would be set by the noise. A planar patch, even of an anisotropic grid, gives 0.3–1.
constexpr double kLineRatio = 0.05;
constexpr std::size_t kSpacingSamples = 4096;
constexpr std::size_t kMaxCandidates = 16;
constexpr std::size_t kMaxPlaneK = 64;
constexpr double kSameSurfaceCos = 0.985;  // normals within ~10°: the same surface
constexpr std::size_t kLeafSize = 10;

// Below this many points one tree (the split and the second thread are not worth it).
constexpr std::size_t kSplitBuildMin = 100000;

void build_tree(ScanSurface::Impl& s) {
  s.bounds = s.cloud.bbox();
  s.origin = s.bounds.center();
  const std::size_t n = s.cloud.points.size();
  s.fpoints.resize(n);
  const bool split = n >= kSplitBuildMin && n < std::numeric_limits<std::uint32_t>::max() &&
                     std::thread::hardware_concurrency() >= 2;
  auto build = [&s](ScanSurface::Impl::Part& part, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) s.fpoints[i] = (s.cloud.points[s.to_cloud(i)] - s.origin).cast<float>();
    part.offset = begin;
    part.adaptor.pts = s.fpoints.data() + begin;
    part.adaptor.count = end - begin;
    part.tree = std::make_unique<detail::KdTree>(3, part.adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));  // builds
  };
  if (!split) {
    s.nparts = 1;
    build(s.parts[0], 0, n);
    return;
  }
  const Vec3 extent = s.bounds.extent();
  extent.maxCoeff(&s.split_dim);
  const int dim = s.split_dim;
  s.perm.resize(n);
  std::iota(s.perm.begin(), s.perm.end(), 0u);
  const std::size_t mid = n / 2;
  std::nth_element(s.perm.begin(), s.perm.begin() + static_cast<std::ptrdiff_t>(mid), s.perm.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return s.cloud.points[a][dim] < s.cloud.points[b][dim]; });
  // Float rounding is monotonic: part 0's float coordinates stay ≤ the median's, part 1's ≥.
  s.split = static_cast<float>(s.cloud.points[s.perm[mid]][dim] - s.origin[dim]);
  s.nparts = 2;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      build(s.parts[0], 0, mid);
    } catch (...) {
      error = std::current_exception();
    }
  });
  try {
    build(s.parts[1], mid, n);
  } catch (...) {
    worker.join();
    throw;
  }
  worker.join();
  if (error) std::rethrow_exception(error);
}

// Lazy plane storage, and the median k-th-neighbour distance (over a subsample) as the spacing.
void prepare_planes(ScanSurface::Impl& s, const ScanSurfaceOptions& o) {
  const std::size_t n = s.cloud.points.size();
  s.plane_k = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(o.plane_neighbours, 3)), 3, n);
  auto* planes = static_cast<ScanSurface::Impl::Plane*>(std::malloc(n * sizeof(ScanSurface::Impl::Plane)));
  auto* state = static_cast<std::atomic<std::uint8_t>*>(std::calloc(n, 1));  // all 0
  if (!planes || !state) {
    std::free(planes), std::free(state);
    throw std::bad_alloc();
  }
  s.planes.reset(planes);
  s.state.reset(state);
  const std::size_t stride = std::max<std::size_t>(1, n / kSpacingSamples);
  std::vector<double> kth;
  std::vector<std::size_t> idx(s.plane_k);
  std::vector<double> d2(s.plane_k);
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t found = s.knn(s.cloud.points[i], s.plane_k, idx.data(), d2.data());
    kth.push_back(std::sqrt(d2[found - 1]));
  }
  std::nth_element(kth.begin(), kth.begin() + static_cast<std::ptrdiff_t>(kth.size() / 2), kth.end());
  s.spacing = kth[kth.size() / 2];
}

// Mesh: median edge length stands in for the spacing; area-weighted vertex normals.
void build_mesh_extras(ScanSurface::Impl& s) {
  auto& m = *s.mesh;
  if (m.face_normals.size() != m.triangles.size()) geom::update_face_normals(m);
  s.cloud.normals.assign(s.cloud.points.size(), Vec3::Zero());
  std::vector<double> edges;
  edges.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = m.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = m.vertices[static_cast<std::size_t>(t[2])];
    const Vec3 area_normal = (b - a).cross(c - a);  // |·| = 2 × area
    for (int j = 0; j < 3; ++j) s.cloud.normals[static_cast<std::size_t>(t[j])] += area_normal;
    edges.push_back((b - a).norm());
  }
  for (auto& nrm : s.cloud.normals)
    if (nrm.squaredNorm() > 0) nrm.normalize();
  if (!edges.empty()) {
    std::nth_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(edges.size() / 2), edges.end());
    s.spacing = edges[edges.size() / 2];
  }
}

}  // namespace

tl::expected<ScanSurface, Error> ScanSurface::from_cloud(geom::PointCloud scan, const ScanSurfaceOptions& options) {
  if (auto ok = detail::validate_points(scan.points, options.min_points, "scan.points"); !ok) return tl::unexpected(ok.error());
  if (!scan.normals.empty() && !scan.has_normals())
    return tl::unexpected(Error{ErrorCode::invalid_options, "scan.normals", "scan.normals must be empty or one per point"});
  for (std::size_t i = 0; i < scan.normals.size(); ++i)
    if (!scan.normals[i].allFinite() || scan.normals[i].squaredNorm() == 0)
      return tl::unexpected(Error{ErrorCode::non_finite, "scan.normals[" + std::to_string(i) + "]",
                                  "non-finite or zero normal scan.normals[" + std::to_string(i) + "]"});
  for (auto& nrm : scan.normals) nrm.normalize();
  if (!(options.max_lateral_mm >= 0))
    return tl::unexpected(Error{ErrorCode::invalid_options, "max_lateral_mm", "max_lateral_mm must be >= 0"});
  auto impl = std::make_shared<Impl>();
  impl->cloud = std::move(scan);
  build_tree(*impl);
  prepare_planes(*impl, options);
  impl->max_lateral = options.max_lateral_mm > 0 ? options.max_lateral_mm : 3 * impl->spacing;
  impl->candidates = std::clamp<std::size_t>(options.plane_candidates, 1, std::min(kMaxCandidates, impl->cloud.points.size()));
  return ScanSurface(std::move(impl));
}

tl::expected<ScanSurface, Error> ScanSurface::from_mesh(geom::TriangleMesh mesh, const ScanSurfaceOptions& options) {
  if (auto ok = detail::validate_points(mesh.vertices, options.min_points, "scan.vertices"); !ok) return tl::unexpected(ok.error());
  if (mesh.triangles.empty())
    return tl::unexpected(Error{ErrorCode::invalid_mesh, "scan.triangles", "the scanned mesh has no triangles"});
  if (const auto bad = geom::find_invalid_triangle(mesh))
    return tl::unexpected(Error{ErrorCode::invalid_mesh, "scan.triangles[" + std::to_string(*bad) + "]",
                                "triangle " + std::to_string(*bad) + " has a vertex index out of range"});
  if (!(options.max_lateral_mm >= 0))
    return tl::unexpected(Error{ErrorCode::invalid_options, "max_lateral_mm", "max_lateral_mm must be >= 0"});
  auto impl = std::make_shared<Impl>();
  impl->cloud.points = mesh.vertices;
  impl->mesh = std::move(mesh);
  build_tree(*impl);
  build_mesh_extras(*impl);
  impl->rays = std::make_unique<cad::RayScene>(*impl->mesh);
  impl->max_lateral = options.max_lateral_mm > 0 ? options.max_lateral_mm : 3 * impl->spacing;
  return ScanSurface(std::move(impl));
}

SurfaceMatch ScanSurface::closest(const Vec3& p, double gate_mm) const {
  const Impl& s = *impl_;
  SurfaceMatch m;
  if (s.mesh) {
    const detail::MeshClosest c = detail::closest_on_mesh(s, p, gate_mm);
    if (!c.found) return m;
    const Vec3& n = s.mesh->face_normals[c.triangle];
    const Vec3 d = p - c.point;
    // Past the border of the scanned mesh the closest point is on a boundary edge, off to the side.
    if ((d - d.dot(n) * n).norm() > s.max_lateral) return m;
    const auto& tri = s.mesh->triangles[c.triangle];
    std::size_t best = static_cast<std::size_t>(tri[0]);
    for (int j = 1; j < 3; ++j) {
      const auto v = static_cast<std::size_t>(tri[j]);
      if ((s.cloud.points[v] - c.point).squaredNorm() < (s.cloud.points[best] - c.point).squaredNorm()) best = v;
    }
    return SurfaceMatch{true, c.point, n, d.norm(), best};
  }
  // The nearest point's plane, unless a point a little further lies on another surface (another
  // normal) that passes closer: near an edge the very nearest point may lie on the other face.
  // Only other surfaces compete, so on a plain face the noise of the planes is not minimised
  // away (taking the least distance of k planes of one face would bias the RMSE low).
  std::size_t idx[kMaxCandidates];
  double d2[kMaxCandidates];
  double best = std::numeric_limits<double>::infinity();
  // Candidates farther than this cannot pass the gate and lateral tests below (|h| ≤ gate and
  // lateral ≤ max_lateral put the scan point within gate + max_lateral, up to the offset of its
  // plane's centre along the normal, covered by one spacing): the search stops there.
  const double reach = gate_mm + s.max_lateral + s.spacing;
  auto offer = [&](std::size_t i, const ScanSurface::Impl::Plane& pl) {
    const double h = (p - pl.centre).dot(pl.normal);
    const Vec3 to_point = p - s.cloud.points[i];
    const double lateral = (to_point - to_point.dot(pl.normal) * pl.normal).norm();
    if (std::abs(h) > gate_mm || lateral > s.max_lateral || std::abs(h) >= best) return;
    best = std::abs(h);
    m = SurfaceMatch{true, p - h * pl.normal, pl.normal, std::abs(h), i};
  };
  const std::size_t found = s.knn_within(p, s.candidates, reach, idx, d2);
  if (found == 0 || std::sqrt(d2[0]) > gate_mm + s.max_lateral) return m;
  const ScanSurface::Impl::Plane first = s.plane(idx[0]);
  // Fast path (scan with normals): when the nearest point's k-neighbourhood holds one surface
  // only and every other candidate lies inside it (closer to the nearest point than its k-th
  // neighbour), no candidate can be on another surface: the loop below would skip them all.
  // Same result with one plane instead of c (the others' planes need not even be computed).
  if (first.flat) {
    bool inside = true;
    const Vec3& q0 = s.cloud.points[idx[0]];
    const double r2 = static_cast<double>(first.reach) * static_cast<double>(first.reach);
    for (std::size_t j = 1; j < found && inside; ++j) inside = (s.cloud.points[idx[j]] - q0).squaredNorm() < r2;
    if (inside) {
      offer(idx[0], first);
      return m;
    }
  }
  for (std::size_t j = 0; j < found; ++j) {
    const std::size_t i = idx[j];
    const ScanSurface::Impl::Plane pl = j == 0 ? first : s.plane(i);
    if (!pl.ok) continue;
    if (j > 0 && first.ok && std::abs(pl.normal.dot(first.normal)) > kSameSurfaceCos) continue;
    offer(i, pl);
  }
  if (m.found || first.ok) return m;
  // Only line-like neighbourhoods (one stripe): the nearest point itself.
  if (d2[0] > gate_mm * gate_mm) return m;
  return SurfaceMatch{true, s.cloud.points[idx[0]], first.normal, std::sqrt(d2[0]), idx[0]};
}

ScanSurface::Impl::Plane ScanSurface::Impl::compute_plane(std::size_t i) const {
  Plane pl;
  std::size_t idx[kMaxPlaneK];
  double d2[kMaxPlaneK];
  // The k nearest, searched within 2 × the median k-th-neighbour distance first (the walk then
  // prunes early), the whole tree where that holds fewer than k: the same k points either way.
  auto nearest = [&](std::size_t k) {
    if (spacing > 0 && k == plane_k) {
      const std::size_t found = knn_within(cloud.points[i], k, 2 * spacing, idx, d2);
      if (found == k) return found;
    }
    return knn(cloud.points[i], k, idx, d2);
  };
  if (cloud.has_normals()) {
    // The scan's own normals win where it has them (an organised or stripe scan's come from its
    // image grid): the plane is the centroid of the k nearest and the point's normal; no PCA.
    const std::size_t found = nearest(plane_k);
    const Vec3& n = cloud.normals[i];
    pl.centre = Vec3::Zero();
    bool flat = found == plane_k;
    for (std::size_t j = 0; j < found; ++j) {
      pl.centre += cloud.points[idx[j]];
      flat = flat && std::abs(cloud.normals[idx[j]].dot(n)) > kSameSurfaceCos;
    }
    pl.centre /= static_cast<double>(found);
    pl.normal = n;
    pl.ok = true;
    if (flat) {
      // Float tree: a point not found may be a rounding closer than the farthest found; a 1 %
      // margin on the reach covers it.
      double reach2 = 0;
      for (std::size_t j = 0; j < found; ++j) reach2 = std::max(reach2, d2[j]);
      pl.reach = static_cast<float>(0.99 * std::sqrt(reach2));
      pl.flat = pl.reach > 0;
    }
    return pl;
  }
  // On a stripe scan the k nearest points may all lie on one stripe (a line): widen the
  // neighbourhood (4k, at most 64) so that it reaches the neighbouring stripes.
  for (const std::size_t k : {plane_k, std::min<std::size_t>(4 * plane_k, kMaxPlaneK)}) {
    const std::size_t found = nearest(std::min(k, kMaxPlaneK));
    pl.centre = Vec3::Zero();
    for (std::size_t j = 0; j < found; ++j) pl.centre += cloud.points[idx[j]];
    pl.centre /= static_cast<double>(found);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < found; ++j) {
      const Vec3 d = cloud.points[idx[j]] - pl.centre;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending
    pl.ok = eig.eigenvalues()(1) > kLineRatio * eig.eigenvalues()(2);
    pl.normal = Vec3(eig.eigenvectors().col(0).normalized());
    if (pl.ok || found < k) break;
  }
  return pl;
}

const geom::PointCloud& ScanSurface::cloud() const { return impl_->cloud; }
bool ScanSurface::has_mesh() const { return impl_->mesh.has_value(); }
const geom::Aabb& ScanSurface::bounds() const { return impl_->bounds; }
double ScanSurface::spacing_mm() const { return impl_->spacing; }
double ScanSurface::max_lateral_mm() const { return impl_->max_lateral; }

}  // namespace seampath::registration
