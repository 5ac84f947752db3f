#include "seampath/export_api/routes.hpp"

#include "request_codec.hpp"
#include "seampath/artifacts/error_status.hpp"
#include "seampath/export/program.hpp"
#include "seampath/http/problem.hpp"
#include "seampath/service/json_request.hpp"

namespace seampath::export_api {
namespace {

http::Response write_programs(const http::Request& req, artifacts::ArtifactClient& artifacts) {
  auto body = service::parse_json_request(req, "export-programs-request.schema.json");
  if (!body) return body.error();
  auto request = decode_request(*body);
  if (!request) return http::field_problem(request.error().pointer, request.error().message);
  auto result = programs::export_programs(*request);
  if (!result) return http::field_problem(result.error().pointer, result.error().message);  // the one mapping: 422

  nlohmann::json ids = nlohmann::json::object(), files = nlohmann::json::array();
  for (const programs::ProgramFile& f : result->files) {
    auto stored = artifacts.put(f.text, f.media_type);
    if (!stored) return artifacts::problem_for(stored.error());
    ids[f.key] = stored->id.str();
    files.push_back({{"key", f.key}, {"artifact", stored->id.str()}, {"file_name", f.file_name},
                     {"media_type", f.media_type}, {"bytes", f.text.size()}});
  }
  const programs::ExportSummary& s = result->summary;
  return service::json_ok(200, {{"programs", std::move(ids)},
                                {"files", std::move(files)},
                                {"summary", {{"control_points", s.control_points},
                                             {"moves", s.moves},
                                             {"weld_length_mm", s.weld_length_mm},
                                             {"path_length_mm", s.path_length_mm},
                                             {"weld_time_s", s.weld_time_s}}},
                                {"warnings", result->warnings}});
}

}  // namespace

void add_export_routes(http::Router& router, artifacts::ArtifactClient& artifacts) {
  router.add(http::Method::post, "/v1/programs", [&artifacts](http::Request& r) { return write_programs(r, artifacts); });
}

}  // namespace seampath::export_api
