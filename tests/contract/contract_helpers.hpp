#pragma once
// Assertions shared by the contract tests: every body is checked against its proto-json schema.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "seampath/http/client.hpp"
#include "seampath/json/schema.hpp"
#include "service_process.hpp"

namespace seampath::contract {

inline http::Client client_for(const ServiceProcess& p) {
  return http::Client(*http::parse_url(p.url()));
}

inline ::testing::AssertionResult matches_schema(const std::string& body, const std::string& schema) {
  auto doc = nlohmann::json::parse(body, nullptr, false);
  if (doc.is_discarded()) return ::testing::AssertionFailure() << "not JSON: " << body;
  auto errors = json::SchemaRegistry::embedded().validate(schema, doc);
  if (errors.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << schema << ": " << errors.front().pointer << ": "
                                       << errors.front().message << " in " << body;
}

// A problem+json response with the given status, valid against problem.schema.json.
inline ::testing::AssertionResult is_problem(const http::ClientResponse& r, unsigned status) {
  if (r.status != status) return ::testing::AssertionFailure() << "status " << r.status << " != " << status << ": " << r.body;
  if (r.headers.get("content-type") != "application/problem+json") {
    return ::testing::AssertionFailure() << "content-type " << r.headers.get("content-type").value_or("<none>");
  }
  if (auto m = matches_schema(r.body, "problem.schema.json"); !m) return m;
  if (nlohmann::json::parse(r.body)["status"] != status) return ::testing::AssertionFailure() << "status field differs";
  return ::testing::AssertionSuccess();
}

struct RawResponse {
  unsigned status = 0;
  std::string head;
  std::string body;
};

// Splits the first response of a raw exchange into status line, headers and body.
inline RawResponse parse_raw(const std::string& raw) {
  RawResponse r;
  const std::size_t end = raw.find("\r\n\r\n");
  if (raw.size() < 12 || !raw.starts_with("HTTP/1.1 ") || end == std::string::npos) return r;
  r.status = static_cast<unsigned>(std::stoi(raw.substr(9, 3)));
  r.head = raw.substr(0, end);
  r.body = raw.substr(end + 4);
  return r;
}

}  // namespace seampath::contract
