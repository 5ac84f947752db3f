#pragma once
// The members POST /v1/register and POST /v1/verify share (schemas have checked their shapes):
// cad_sample, scan, initial_transform, method, options, decoded and read in that order, cheap
// checks first, so that a bad member fails before any artifact is fetched.
#include <cstddef>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/registration/icp.hpp"
#include "surface_cache.hpp"

namespace seampath::registration_api {

struct RequestInputs {
  geom::PointCloud cad_sample;
  std::size_t cad_dropped_non_finite = 0;
  CachedSurface scan;
  std::string scan_pointer;  // "/scan/cloud" or "/scan/mesh": where scan errors point
  Eigen::Isometry3d T_init = Eigen::Isometry3d::Identity();
  registration::IcpOptions icp;
  double read_ms = 0;  // CAD sample and scan (0 for a cached scan)
};

tl::expected<RequestInputs, http::Response> read_request_inputs(const nlohmann::json& body,
                                                                artifacts::ArtifactClient& artifacts,
                                                                SurfaceCache& surfaces, const RegistrationLimits& limits);

// The "inputs" member of both responses (registration-inputs.schema.json).
nlohmann::json encode_inputs(const RequestInputs& in);

}  // namespace seampath::registration_api
