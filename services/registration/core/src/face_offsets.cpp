// The scan's offset from each planar face of the CAD sample (see face_offsets.hpp). A plate of
// the real part welded 1 mm off its place fits as a shift of the whole part where nothing else
// fixes that direction; where something does (a block, another plate's edge), the pose follows
// the larger face and the other sits a millimetre off the scan: small against the global RMSE
// over the whole sample, plain on that face alone.
#include "face_offsets.hpp"

#include <algorithm>
#include <cmath>

namespace seampath::registration::detail {

namespace {
constexpr double kSameNormalCos = 0.985;  // 10°
constexpr double kSamePlaneMm = 1;
constexpr std::size_t kMaxFaces = 64;

double median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

std::vector<FaceOffset> face_offsets(const geom::PointCloud& cad_sample, const std::vector<double>& offsets,
                                     std::size_t min_samples) {
  std::vector<FaceOffset> out;
  if (!cad_sample.has_normals() || offsets.size() != cad_sample.points.size()) return out;
  struct Face {
    geom::Vec3 n;
    double d;
    std::vector<std::size_t> members;
  };
  std::vector<Face> faces;
  for (std::size_t i = 0; i < cad_sample.points.size(); ++i) {
    if (!std::isfinite(offsets[i]) || !(cad_sample.normals[i].squaredNorm() > 0.25)) continue;
    const geom::Vec3 n = cad_sample.normals[i].normalized();
    const geom::Vec3& x = cad_sample.points[i];
    auto f = std::find_if(faces.begin(), faces.end(), [&](const Face& face) {
      return face.n.dot(n) > kSameNormalCos && std::abs(face.n.dot(x) - face.d) < kSamePlaneMm;
    });
    if (f == faces.end()) {
      if (faces.size() == kMaxFaces) continue;
      faces.push_back({n, n.dot(x), {}});
      f = faces.end() - 1;
    }
    f->members.push_back(i);
  }
  for (const Face& face : faces) {
    if (face.members.size() < std::max<std::size_t>(min_samples, 1)) continue;
    std::vector<double> v;
    FaceOffset fo;
    fo.normal = face.n;
    for (const std::size_t i : face.members) v.push_back(offsets[i]), fo.centre += cad_sample.points[i];
    fo.samples = v.size();
    fo.centre /= static_cast<double>(v.size());
    fo.offset_mm = median(v);
    for (double& x : v) x = std::abs(x - fo.offset_mm);
    fo.spread_mm = 1.4826 * median(v);
    out.push_back(fo);
  }
  return out;
}

}  // namespace seampath::registration::detail
