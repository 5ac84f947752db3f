#include "seampath/registration_api/routes.hpp"

#include "problems.hpp"
#include "request_inputs.hpp"
#include "result_codec.hpp"
#include "seampath/service/json_request.hpp"
#include "service.hpp"

namespace seampath::registration_api {

http::Response RegistrationService::register_scan(const http::Request& req) {
  const auto start = Clock::now();
  auto body = service::parse_json_request(req, "registration-register-request.schema.json");
  if (!body) return body.error();
  auto in = read_request_inputs(*body, artifacts_, surfaces_, limits_);
  if (!in) return in.error();
  auto icp = registration::register_icp(in->cad_sample, in->scan.surface(), in->T_init, in->icp);
  if (!icp) return problem_for(icp.error(), in->scan_pointer);
  nlohmann::json out = encode_icp(*icp);
  out["inputs"] = encode_inputs(*in);
  out["timing_ms"]["read"] = in->read_ms;
  out["timing_ms"]["surface"] = in->scan.build_ms;
  out["timing_ms"]["total"] = ms_since(start);
  return service::json_ok(200, out);
}

std::shared_ptr<RegistrationService> add_registration_routes(http::Router& router, artifacts::ArtifactClient& artifacts,
                                                             const RegistrationLimits& limits) {
  auto service = std::make_shared<RegistrationService>(artifacts, limits);
  http::RouteOptions options;
  options.max_body_bytes = limits.max_body_bytes;
  // The router holds the handlers; they hold the service, so it lives as long as the router.
  router.add(http::Method::post, "/v1/register", [service](http::Request& r) { return service->register_scan(r); }, options);
  router.add(http::Method::post, "/v1/verify", [service](http::Request& r) { return service->verify(r); }, options);
  return service;
}

}  // namespace seampath::registration_api
