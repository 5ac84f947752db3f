#pragma once
// Request members shared by the scan routes: an optional pose, and a cloud artifact with its
// format and units. /cloud and /merge read clouds the same way and point errors at the same
// fields (`at` is the JSON Pointer of the object holding them: "" for the body, "/patches/2").
#include <chrono>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/message.hpp"
#include "seampath/cloud/cloud_io.hpp"

namespace seampath::scan_api {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// spec[key] as a pose (base ← frame), identity when absent; a 422 naming at/key/... when invalid.
tl::expected<Eigen::Isometry3d, http::Response> optional_pose(const nlohmann::json& spec,
                                                              const std::string& key,
                                                              const std::string& at);

// spec["cloud"] fetched and parsed with spec's optional "format" (default: detect) and "units"
// (default mm); 404 naming at/cloud for a missing artifact, other store errors as
// artifacts::problem_for, 422 naming at/cloud for bytes that are no cloud.
tl::expected<cloud::CloudRead, http::Response> read_cloud_input(artifacts::ArtifactClient& artifacts,
                                                               const nlohmann::json& spec,
                                                               const std::string& at);

}  // namespace seampath::scan_api
