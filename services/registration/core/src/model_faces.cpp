// The registered CAD's faces at a control point (see model_faces.hpp).
#include "model_faces.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace seampath::registration::detail {

namespace {
constexpr double kSameFaceCos = 0.94;  // 20°
constexpr std::size_t kMinSamples = 5;
constexpr double kCoplanarMm = 1;      // a sample this far off a face's plane is on a parallel face
}  // namespace

std::vector<ModelFace> model_faces_at(const geom::Vec3& p2, const geom::PointCloud& cad_sample, const Eigen::Isometry3d& T,
                                      double radius_mm) {
  std::vector<ModelFace> out;
  if (!cad_sample.has_normals()) return out;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < cad_sample.points.size(); ++i) {
    const double d2 = (cad_sample.points[i] - p2).squaredNorm();
    if (d2 <= radius_mm * radius_mm && cad_sample.normals[i].squaredNorm() > 0.25) near.emplace_back(d2, i);
  }
  std::sort(near.begin(), near.end());
  std::vector<std::size_t> seeds;  // the nearest sample of each face
  for (const auto& [d2, i] : near) {
    const geom::Vec3 n = cad_sample.normals[i].normalized();
    if (std::none_of(seeds.begin(), seeds.end(), [&](std::size_t s) { return cad_sample.normals[s].normalized().dot(n) > kSameFaceCos; }))
      seeds.push_back(i);
    if (seeds.size() == 2) break;
  }
  for (const std::size_t s : seeds) {
    const geom::Vec3 seed = cad_sample.normals[s].normalized();
    geom::Vec3 c = geom::Vec3::Zero(), n = geom::Vec3::Zero();
    std::size_t count = 0;
    for (const auto& [d2, i] : near) {
      const geom::Vec3 ni = cad_sample.normals[i].normalized();
      // Of the same orientation and in the same plane: a lap's upper top lies parallel to the
      // lower plate's, 10 mm above it, and is another face.
      if (ni.dot(seed) <= kSameFaceCos || std::abs(seed.dot(cad_sample.points[i] - cad_sample.points[s])) > kCoplanarMm) continue;
      c += cad_sample.points[i], n += ni, ++count;
    }
    if (count < kMinSamples || !(n.norm() > 0)) continue;
    c /= static_cast<double>(count);
    const geom::Vec3 normal = (T.linear() * n).normalized();
    out.push_back({normal, normal.dot(T * c)});
  }
  return out;
}

}  // namespace seampath::registration::detail
