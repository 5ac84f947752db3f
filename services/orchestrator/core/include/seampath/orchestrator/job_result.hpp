#pragma once
// A job's `result` (DESIGN.md §5) from its step outputs, and the verified path handed to export.
// The verify output is the orchestrator's normalised form (see the verify step adapter):
//   {verdict, reasons, global_rmse_mm, local_rmse_mm, transform (4×4, T_scan_cad),
//    control_points: [{registered, translated, deviation_mm}]}
// Each control point's registered frame is T·(the CAD weld frame); the approach and retreat
// points move with the weld point from T·p2 to its translated position on the scan.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/orchestrator/job_plan.hpp"

namespace seampath::orchestrator {

struct VerifiedPoint {
  nlohmann::json cad, registered, translated;  // [x,y,z]
  double deviation_mm = 0;
  nlohmann::json approach, weld, retreat;      // pose form, base frame, after translation
};

tl::expected<std::vector<VerifiedPoint>, std::string> verified_path(const nlohmann::json& request,
                                                                    const StepOutputs& outputs);
tl::expected<nlohmann::json, std::string> assemble_result(const nlohmann::json& request,
                                                          const StepOutputs& outputs);

}  // namespace seampath::orchestrator
