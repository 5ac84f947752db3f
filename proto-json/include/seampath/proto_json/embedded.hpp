#pragma once
// The files of proto-json/, embedded at build time, keyed by their path relative to proto-json/
// (e.g. "common/problem.schema.json", "cad/openapi.json").
#include <map>
#include <string>
#include <string_view>

namespace seampath::proto_json {
const std::map<std::string, std::string_view, std::less<>>& files();
}  // namespace seampath::proto_json
