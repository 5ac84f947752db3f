#pragma once
// JSON Schema (draft 7) validation with valijson against the schemas of proto-json/, which are
// compiled into the binary. A schema refers to another by its file name ("pose.schema.json").
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "seampath/json/field_error.hpp"

namespace seampath::json {

class SchemaRegistry {
 public:
  // The registry over the embedded proto-json/schemas; schemas are parsed on first use.
  static const SchemaRegistry& embedded();
  ~SchemaRegistry();

  // Validates `doc` against proto-json/schemas/<name>; an empty result means valid.
  // Throws std::out_of_range for an unknown schema name (a programming error).
  std::vector<FieldError> validate(std::string_view name, const nlohmann::json& doc) const;
  bool has(std::string_view name) const;

 private:
  SchemaRegistry();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The raw text of a proto-json file by its path relative to proto-json/, or nullptr.
const std::string_view* proto_file(std::string_view path);

// An OpenAPI document of proto-json/openapi/ with every external "$ref" to a schema file
// inlined under components/schemas, so that it stands alone when served.
nlohmann::json bundled_openapi(std::string_view service);

}  // namespace seampath::json
