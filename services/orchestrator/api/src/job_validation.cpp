#include "job_validation.hpp"

#include "seampath/json/schema.hpp"

namespace seampath::orchestrator_api {
namespace {

// A pass-through block is checked against the schema of the service request it ends up in, so
// a typo fails the submission (422 at /export/settings/…) rather than the job's last step.
void check_passthrough(const nlohmann::json& block, const char* schema, const std::string& base,
                       nlohmann::json probe, std::vector<http::FieldProblem>& out) {
  const auto& registry = json::SchemaRegistry::embedded();
  if (!registry.has(schema)) return;
  for (const auto& [key, value] : block.items()) probe[key] = value;
  for (auto& e : registry.validate(schema, probe)) out.push_back({base + e.pointer, e.message});
}

void check_passthroughs(const nlohmann::json& request, std::vector<http::FieldProblem>& out) {
  const std::string id = "sha256:" + std::string(64, '0');  // stands in for the step outputs
  if (request.contains("registration")) {
    check_passthrough(request["registration"], "registration-verify-request.schema.json", "/registration",
                      {{"cad_sample", id}, {"scan", {{"cloud", id}}}, {"control_points", nlohmann::json::array()}}, out);
  }
  if (request.contains("export")) {
    const nlohmann::json pose = {{"position", {0, 0, 0}}, {"quaternion", {1, 0, 0, 0}}};
    check_passthrough(request["export"], "export-programs-request.schema.json", "/export",
                      {{"formats", {"rapid"}}, {"path", {{{"approach", pose}, {"weld", pose}, {"retreat", pose}}}}}, out);
  }
}

void check_artifact(const nlohmann::json& value, const std::string& pointer, const orchestrator::ArtifactStore& store,
                    std::vector<http::FieldProblem>& out) {
  auto id = artifacts::ArtifactId::parse(value.get<std::string>());  // the schema checked the form
  if (!id) {
    out.push_back({pointer, id.error().message});
    return;
  }
  auto info = store.info(*id);
  if (info) return;
  out.push_back({pointer, info.error().code == artifacts::ErrorCode::not_found
                              ? "no artifact " + id->str() + " in the store; upload it first (POST /v1/artifacts)"
                              : "the artifact store could not be read: " + info.error().message});
}

}  // namespace

std::vector<http::FieldProblem> check_job_request(const nlohmann::json& request,
                                                  const orchestrator::ArtifactStore& store) {
  std::vector<http::FieldProblem> out;
  if (request.contains("cad")) check_artifact(request["cad"]["artifact"], "/cad/artifact", store, out);
  bool any_image = false;
  const auto& scans = request["scans"];
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const std::string base = "/scans/" + std::to_string(i);
    if (scans[i].contains("image")) {
      any_image = true;
      check_artifact(scans[i]["image"], base + "/image", store, out);
    } else {
      check_artifact(scans[i]["cloud"], base + "/cloud", store, out);
    }
  }
  if (!request.contains("cad") && !any_image) {
    // An organised PCD cloud also gets a mesh, but whether a cloud is organised shows only once
    // the scan step has read it: an online job is refused here rather than failing mid-way.
    out.push_back({"/scans", "online mode (no cad) picks on a scanned mesh: give at least one image scan"});
  }
  if (request.contains("cad") && !any_image && !request.contains("view")) {
    out.push_back({"/view", "every scan is a cloud, so the view of the visible CAD surface must be given"});
  }
  check_passthroughs(request, out);
  return out;
}

}  // namespace seampath::orchestrator_api
