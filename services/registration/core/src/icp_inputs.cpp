// What register_icp works on: its inputs checked, then the CAD sample subsampled (a spatially
// uniform every-k-th of the sample in Morton order).
#include <cmath>
#include <string>

#include "icp_internal.hpp"
#include "validation.hpp"

namespace seampath::registration::detail {
namespace {

tl::expected<void, Error> validate_options(const IcpOptions& o) {
  auto bad = [](const char* field, const char* what) {
    return tl::unexpected(Error{ErrorCode::invalid_options, field, std::string(field) + " " + what});
  };
  if (o.max_iterations < 1) return bad("max_iterations", "must be >= 1");
  if (!(o.max_correspondence_mm > 0) || !std::isfinite(o.max_correspondence_mm))
    return bad("max_correspondence_mm", "must be a positive number");
  if (!(o.kernel_scale_mm >= 0) || !(o.min_kernel_scale_mm > 0)) return bad("kernel_scale_mm", "must be >= 0 (min > 0)");
  if (!(o.rotation_epsilon_deg >= 0) || !(o.translation_epsilon_mm >= 0) || !(o.relative_rmse_epsilon >= 0))
    return bad("epsilon", "convergence thresholds must be >= 0");
  return {};
}

}  // namespace

tl::expected<void, Error> validate_icp_inputs(const geom::PointCloud& cad_sample, const ScanSurface& scan,
                                              const Eigen::Isometry3d& T_init, const IcpOptions& options) {
  if (auto ok = validate_options(options); !ok) return tl::unexpected(ok.error());
  if (auto ok = validate_points(cad_sample.points, options.min_points, "cad_sample.points"); !ok)
    return tl::unexpected(ok.error());
  const bool normals = cad_sample.has_normals();
  if (!cad_sample.normals.empty() && !normals)
    return tl::unexpected(Error{ErrorCode::invalid_options, "cad_sample.normals", "cad_sample.normals must be empty or one per point"});
  for (std::size_t i = 0; normals && i < cad_sample.normals.size(); ++i)
    if (!cad_sample.normals[i].allFinite())
      return tl::unexpected(Error{ErrorCode::non_finite, "cad_sample.normals[" + std::to_string(i) + "]",
                                  "non-finite normal cad_sample.normals[" + std::to_string(i) + "]"});
  if (options.method == IcpMethod::symmetric && !normals)
    return tl::unexpected(Error{ErrorCode::missing_normals, "cad_sample.normals", "the symmetric objective needs CAD normals"});
  if (auto ok = validate_rigid(T_init, "initial_transform"); !ok) return tl::unexpected(ok.error());
  if (auto ok = validate_units(cad_sample.bbox(), scan.bounds(), options.unit_ratio_limit); !ok)
    return tl::unexpected(ok.error());
  return {};
}

IcpSample subsample_for_icp(const geom::PointCloud& cad_sample, std::size_t sample_points) {
  // The sample in Morton order, every k-th where it holds more than sample_points (normals made
  // unit: n_p + n_q assumes it).
  const bool normals = cad_sample.has_normals();
  const std::vector<std::size_t> order = spatial_order(cad_sample.points);
  const std::size_t cap = sample_points > 0 ? sample_points : order.size();
  const std::size_t stride = (order.size() + cap - 1) / cap;
  IcpSample s;
  s.points.reserve(order.size() / stride + 1), s.normals.reserve(normals ? order.size() / stride + 1 : 0);
  for (std::size_t i = 0; i < order.size(); i += stride) {
    s.points.push_back(cad_sample.points[order[i]]);
    if (normals) s.normals.push_back(cad_sample.normals[order[i]].normalized());
  }
  return s;
}

}  // namespace seampath::registration::detail
