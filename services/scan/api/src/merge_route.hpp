#pragma once
#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/message.hpp"
#include "seampath/scan_api/routes.hpp"

namespace seampath::scan_api {

// POST /v1/scans/merge (scan-merge-request.schema.json → scan-merge-response.schema.json).
http::Response merge_patches(const http::Request& req, artifacts::ArtifactClient& artifacts,
                             const ScanLimits& limits);

}  // namespace seampath::scan_api
