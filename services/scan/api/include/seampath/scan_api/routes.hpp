#pragma once
// HTTP shell of the scan service (DESIGN.md §5): parse, validate, call seampath_scan_core, serialise.
#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/router.hpp"

namespace seampath::scan_api {

// Registers /v1/scans/decode and /v1/scans/cloud; `artifacts` must outlive the router.
void add_scan_routes(http::Router& router, artifacts::ArtifactClient& artifacts);

}  // namespace seampath::scan_api
