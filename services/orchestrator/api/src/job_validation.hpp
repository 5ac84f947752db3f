#pragma once
// What the schema cannot say about a job request: every artifact it names is in the store,
// and the visible-surface view can be derived (DESIGN.md §5). Each problem names its field.
#include <vector>

#include <nlohmann/json.hpp>

#include "seampath/http/problem.hpp"
#include "seampath/orchestrator/artifact_store.hpp"

namespace seampath::orchestrator_api {

std::vector<http::FieldProblem> check_job_request(const nlohmann::json& request,
                                                  const orchestrator::ArtifactStore& store);

}  // namespace seampath::orchestrator_api
