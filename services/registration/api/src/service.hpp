#pragma once
// The handlers' shared state: the artifact client, the limits and the scan-surface cache.
#include "seampath/http/message.hpp"
#include "seampath/registration_api/routes.hpp"
#include "surface_cache.hpp"

namespace seampath::registration_api {

class RegistrationService {
 public:
  RegistrationService(artifacts::ArtifactClient& artifacts, const RegistrationLimits& limits)
      : artifacts_(artifacts), limits_(limits), surfaces_(artifacts, limits) {}

  http::Response register_scan(const http::Request& req);  // POST /v1/register (routes.cpp)
  http::Response verify(const http::Request& req);         // POST /v1/verify (verify_route.cpp)

 private:
  artifacts::ArtifactClient& artifacts_;
  RegistrationLimits limits_;
  SurfaceCache surfaces_;
};

}  // namespace seampath::registration_api
