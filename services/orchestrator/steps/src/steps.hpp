#pragma once
// The step adapters: each builds one service request from the job request and the outputs of
// earlier steps, and returns the service's response as the step's output (stored verbatim,
// except verify and export, which are normalised to the orchestrator's form).
#include "service_call.hpp"

namespace seampath::orchestrator_steps {

using orchestrator::StepContext;
using orchestrator::StepOutcome;

StepOutcome load_mesh(const Service& cad, const StepContext& ctx);       // POST /v1/meshes
StepOutcome load_scan_mesh(const Service& cad, const StepContext& ctx);  // online: the scan's mesh
StepOutcome make_path(const Service& cad, const StepContext& ctx);       // POST /v1/meshes/{id}/path
StepOutcome visible(const Service& cad, const StepContext& ctx);         // POST /v1/meshes/{id}/visible
StepOutcome scan(const Service& scan, const StepContext& ctx, int index);  // /v1/scans/decode or /cloud
StepOutcome merge(const Service& scan, const StepContext& ctx);          // POST /v1/scans/merge
StepOutcome verify(const Service& registration, const StepContext& ctx);  // POST /v1/verify
StepOutcome export_programs(const Service& exporter, const StepContext& ctx);  // POST /v1/programs

}  // namespace seampath::orchestrator_steps
