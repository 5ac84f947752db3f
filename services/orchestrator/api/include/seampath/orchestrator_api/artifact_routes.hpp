#pragma once
// HTTP shell of the artifact store: POST /v1/artifacts, GET and HEAD /v1/artifacts/{id}.
#include "seampath/http/router.hpp"
#include "seampath/orchestrator/artifact_store.hpp"

namespace seampath::orchestrator_api {

// The store must outlive the router.
void add_artifact_routes(http::Router& router, orchestrator::ArtifactStore& store);

}  // namespace seampath::orchestrator_api
