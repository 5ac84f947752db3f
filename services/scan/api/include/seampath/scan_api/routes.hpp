#pragma once
// HTTP shell of the scan service (DESIGN.md §5): parse, validate, call seampath_scan_core, serialise.
#include <cstddef>

#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/router.hpp"

namespace seampath::scan_api {

struct ScanLimits {
  std::size_t max_merge_patches = 64;  // patches in one POST /v1/scans/merge
};

// Registers /v1/scans/decode, /cloud, /merge and /simulate; `artifacts` must outlive the router.
void add_scan_routes(http::Router& router, artifacts::ArtifactClient& artifacts,
                     const ScanLimits& limits = {});

}  // namespace seampath::scan_api
