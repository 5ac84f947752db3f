#pragma once
// HTTP shell of the export service (DESIGN.md §5, issue 6): parse, validate, call
// seampath_export_core, store each file as an artifact, answer with ids and a summary.
#include "seampath/artifacts/artifact_client.hpp"
#include "seampath/http/router.hpp"

namespace seampath::export_api {

// Registers POST /v1/programs; `artifacts` must outlive the router.
void add_export_routes(http::Router& router, artifacts::ArtifactClient& artifacts);

}  // namespace seampath::export_api
