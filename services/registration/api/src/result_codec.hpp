#pragma once
// Core results → the JSON of registration-icp-result.schema.json and
// registration-verify-response.schema.json.
#include <nlohmann/json.hpp>

#include "seampath/registration/verify.hpp"

namespace seampath::registration_api {

// The ICP result, timing_ms holding the core's split (setup, correspondences, solve, icp).
nlohmann::json encode_icp(const registration::IcpResult& r);

// verdict, reasons, global_rmse_mm (null when not registered), local_rmse_mm, residuals,
// transform, icp, control_points; the route adds inputs, residuals_artifact and timing_ms.
nlohmann::json encode_verify(const registration::VerifyResult& r, double residual_gate_mm);

}  // namespace seampath::registration_api
