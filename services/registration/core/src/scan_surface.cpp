// ScanSurface: built from a cloud (surfels of a dense one, surfels.cpp) or a mesh, with a k-d tree
// (nanoflann) over its points and their local planes (cloud) or the mesh's triangles (Embree,
// surface_mesh.cpp). The point-to-surface query of every later step is in surface_query.cpp.
#include "seampath/registration/scan_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <exception>
#include <numeric>
#include <string>
#include <thread>

#include <Eigen/Eigenvalues>

#include "parallel.hpp"
#include "surface_impl.hpp"
#include "surfels.hpp"
#include "validation.hpp"

namespace seampath::registration {
namespace {

using geom::Vec3;

// Below this ratio of the middle to the largest PCA eigenvalue the neighbours lie on a line
// (one stripe of a stripe scan) and their "plane" is any plane through that line: its normal
// would be set by the noise. A planar patch, even of an anisotropic grid, gives 0.3–1.
constexpr double kLineRatio = 0.05;
constexpr std::size_t kSpacingSamples = 256;  // the real tee scan: 7.34 mm from 256, 7.38 from 1,024
constexpr std::size_t kMaxPlaneK = 64;
constexpr std::size_t kLeafSize = 10;

// Below this many points one tree: the split and the second thread are not worth it there (at
// 40k points, the bunny, the two halves in parallel build the surface in 3.1 ms against 5.4).
constexpr std::size_t kSplitBuildMin = 20000;

void build_tree(ScanSurface::Impl& s, const geom::Aabb& bounds, unsigned threads) {
  s.bounds = bounds;
  s.origin = s.bounds.center();
  const std::size_t n = s.cloud.points.size();
  s.fpoints.resize(n);
  const bool split = n >= kSplitBuildMin && n < std::numeric_limits<std::uint32_t>::max() &&
                     detail::resolve_threads(threads, n) >= 2;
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
  if (s.cloud.has_normals()) s.wide = std::min(ScanSurface::Impl::kMaxWide, std::min(kMaxPlaneK, 2 * s.plane_k));
  if (s.wide > 0 && n < std::numeric_limits<std::uint32_t>::max()) {
    auto* neighbours = static_cast<std::uint32_t*>(std::malloc(n * s.wide * sizeof(std::uint32_t)));
    if (!neighbours) throw std::bad_alloc();
    s.neighbours.reset(neighbours);
  }
  const std::size_t stride = std::max<std::size_t>(1, n / kSpacingSamples);
  std::vector<double> kth((n + stride - 1) / stride);
  detail::parallel_chunks(kth.size(), o.threads, [&](std::size_t b, std::size_t e) {
    std::vector<std::size_t> idx(s.plane_k);
    std::vector<double> d2(s.plane_k);
    for (std::size_t j = b; j < e; ++j) {
      const std::size_t found = s.knn(s.cloud.points[j * stride], s.plane_k, idx.data(), d2.data());
      kth[j] = std::sqrt(d2[found - 1]);
    }
  });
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
  const auto box = detail::validate_points(scan.points, options.min_points, "scan.points");
  if (!box) return tl::unexpected(box.error());
  if (!scan.normals.empty() && !scan.has_normals())
    return tl::unexpected(Error{ErrorCode::invalid_options, "scan.normals", "scan.normals must be empty or one per point"});
  for (std::size_t i = 0; i < scan.normals.size(); ++i) {
    Vec3& nrm = scan.normals[i];
    const double length2 = nrm.squaredNorm();
    if (!nrm.allFinite() || length2 == 0)
      return tl::unexpected(Error{ErrorCode::non_finite, "scan.normals[" + std::to_string(i) + "]",
                                  "non-finite or zero normal scan.normals[" + std::to_string(i) + "]"});
    if (std::abs(length2 - 1) > 1e-12) nrm /= std::sqrt(length2);  // unit ones are left unwritten
  }
  if (!(options.max_lateral_mm >= 0))
    return tl::unexpected(Error{ErrorCode::invalid_options, "max_lateral_mm", "max_lateral_mm must be >= 0"});
  if (!(options.surfel_mm >= 0) || !std::isfinite(options.surfel_mm))
    return tl::unexpected(Error{ErrorCode::invalid_options, "surfel_mm", "surfel_mm must be >= 0"});
  if (!(options.surfel_points >= 1) || !std::isfinite(options.surfel_points))
    return tl::unexpected(Error{ErrorCode::invalid_options, "surfel_points", "surfel_points must be >= 1"});
  auto impl = std::make_shared<Impl>();
  const bool dense = options.surfel_min_points > 0 && scan.points.size() >= options.surfel_min_points && scan.has_normals();
  const double voxel = !dense ? 0.0 : options.surfel_mm > 0 ? options.surfel_mm : detail::surfel_voxel_mm(*box, scan.points, options.surfel_points);
  if (voxel > 0) {
    impl->cloud = detail::reduce_to_surfels(scan, *box, voxel, options.threads);
    impl->input = std::move(scan);
    impl->surfel_mm = voxel;
  } else {
    impl->cloud = std::move(scan);
  }
  impl->candidates = std::clamp<std::size_t>(options.plane_candidates, 1, std::min(detail::kMaxCandidates, impl->cloud.points.size()));
  build_tree(*impl, *box, options.threads);
  prepare_planes(*impl, options);
  // Surfels: the border test keeps the scale of the scan's own points (their spacing is the
  // surfels' × √(surfels / points)), but never below the voxel that a surfel's centre stands for.
  const double point_spacing = impl->input.points.empty() ? impl->spacing
      : impl->spacing * std::sqrt(static_cast<double>(impl->cloud.points.size()) / static_cast<double>(impl->input.points.size()));
  impl->max_lateral = options.max_lateral_mm > 0 ? options.max_lateral_mm : std::max(3 * point_spacing, impl->surfel_mm);
  return ScanSurface(std::move(impl));
}

tl::expected<ScanSurface, Error> ScanSurface::from_mesh(geom::TriangleMesh mesh, const ScanSurfaceOptions& options) {
  const auto box = detail::validate_points(mesh.vertices, options.min_points, "scan.vertices");
  if (!box) return tl::unexpected(box.error());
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
  build_tree(*impl, *box, options.threads);
  build_mesh_extras(*impl);
  impl->rays = std::make_unique<raycast::RayScene>(*impl->mesh);
  impl->max_lateral = options.max_lateral_mm > 0 ? options.max_lateral_mm : 3 * impl->spacing;
  return ScanSurface(std::move(impl));
}

ScanSurface::Impl::Plane ScanSurface::Impl::compute_plane(std::size_t i, std::uint32_t* wide_indices) const {
  Plane pl;
  std::size_t idx[kMaxPlaneK];
  double d2[kMaxPlaneK];
  // The k nearest, searched within 2 × the median k-th-neighbour distance first (the walk then
  // prunes early), the whole tree where that holds fewer than k: the same k points either way.
  auto nearest = [&](std::size_t k) {
    if (spacing > 0 && k <= 2 * plane_k) {
      // The k-th neighbour lies near √(k / plane_k) × the spacing on a surface.
      const double radius = 2 * spacing * std::sqrt(static_cast<double>(k) / static_cast<double>(plane_k));
      const std::size_t found = knn_within(cloud.points[i], k, radius, idx, d2);
      if (found == k) return found;
    }
    return knn(cloud.points[i], k, idx, d2);
  };
  if (cloud.has_normals()) {
    // The scan's own normals win where it has them (an organised or stripe scan's come from its
    // image grid): the plane is the point's normal through the centroid of those of its k
    // nearest on its own surface (normals within ~10°: near an edge the other face's points
    // would pull it off this face); no PCA. The one-surface test (flat, reach) looks twice as
    // far, 2k neighbours: the wider the reach, the more queries one point decides (Plane::others).
    const std::size_t found = nearest(wide);
    const Vec3& n = cloud.normals[i];
    pl.centre = Vec3::Zero();
    std::size_t same = 0, same_wide = 0;
    for (std::size_t j = 0; j < found; ++j) {
      if (std::abs(cloud.normals[idx[j]].dot(n)) <= detail::kSameSurfaceCos) continue;
      ++same_wide;
      if (j >= plane_k) continue;
      pl.centre += cloud.points[idx[j]];
      ++same;
    }
    const bool flat = found == wide && same_wide == found;
    pl.centre = same > 0 ? Vec3(pl.centre / static_cast<double>(same)) : cloud.points[i];
    pl.normal = n;
    pl.ok = true;
    // Float tree: a point not found may be a rounding closer than the farthest found; a 1 %
    // margin on the reach covers it. Fewer found than asked: they are the whole scan.
    double reach2 = 0;
    for (std::size_t j = 0; j < found; ++j) reach2 = std::max(reach2, d2[j]);
    pl.reach = found < wide ? std::numeric_limits<float>::infinity() : static_cast<float>(0.99 * std::sqrt(reach2));
    pl.flat = flat && pl.reach > 0;
    if (candidates >= 1 && candidates <= found) pl.others = static_cast<float>(1.01 * std::sqrt(d2[candidates - 1]));
    if (neighbours && pl.reach > 0) {
      for (std::size_t j = 0; j < found; ++j) wide_indices[j] = static_cast<std::uint32_t>(idx[j]);
      pl.wide_count = static_cast<std::uint8_t>(found);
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

std::vector<geom::Vec3> ScanSurface::points_within(const geom::Vec3& p, double radius_mm) const {
  std::vector<std::pair<std::size_t, float>> found;
  if (p.allFinite() && radius_mm > 0 && std::isfinite(radius_mm)) impl_->within(p, radius_mm, found);
  std::vector<geom::Vec3> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(impl_->cloud.points[f.first]);
  return out;
}
const geom::PointCloud& ScanSurface::cloud() const { return impl_->input.points.empty() ? impl_->cloud : impl_->input; }
std::size_t ScanSurface::surfel_count() const { return impl_->input.points.empty() ? 0 : impl_->cloud.points.size(); }
double ScanSurface::surfel_mm() const { return impl_->surfel_mm; }
bool ScanSurface::has_mesh() const { return impl_->mesh.has_value(); }
const geom::Aabb& ScanSurface::bounds() const { return impl_->bounds; }
double ScanSurface::spacing_mm() const { return impl_->spacing; }
double ScanSurface::max_lateral_mm() const { return impl_->max_lateral; }

}  // namespace seampath::registration
