// Inlines the schema files an OpenAPI document refers to, so /openapi.json stands alone.
#include <deque>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "seampath/json/schema.hpp"

namespace seampath::json {
namespace {

// "../schemas/pose.schema.json#/definitions/x" → {"pose", "/definitions/x"}.
std::pair<std::string, std::string> split_file_ref(const std::string& ref) {
  std::size_t hash = ref.find('#');
  std::string file = ref.substr(0, hash);
  std::string fragment = hash == std::string::npos ? "" : ref.substr(hash + 1);
  std::size_t slash = file.rfind('/');
  if (slash != std::string::npos) file = file.substr(slash + 1);
  constexpr std::string_view suffix = ".schema.json";
  if (!file.ends_with(suffix)) throw std::runtime_error("unexpected $ref: " + ref);
  return {file.substr(0, file.size() - suffix.size()), fragment};
}

// Rewrites refs in `node`; `self` names the schema file the node came from ("" for the OpenAPI
// document), so that its local "#/..." refs keep pointing into it once it is inlined.
void rewrite_refs(nlohmann::json& node, const std::string& self, std::deque<std::string>& todo) {
  if (node.is_object()) {
    for (auto& [key, value] : node.items()) {
      if (key == "$ref" && value.is_string()) {
        std::string ref = value.get<std::string>();
        if (ref.starts_with("#")) {
          if (!self.empty()) value = "#/components/schemas/" + self + ref.substr(1);
        } else {
          auto [name, fragment] = split_file_ref(ref);
          todo.push_back(name);
          value = "#/components/schemas/" + name + fragment;
        }
      } else {
        rewrite_refs(value, self, todo);
      }
    }
  } else if (node.is_array()) {
    for (auto& item : node) rewrite_refs(item, self, todo);
  }
}

}  // namespace

nlohmann::json bundled_openapi(std::string_view service) {
  std::string path = "openapi/";
  path.append(service).append(".openapi.json");
  const std::string_view* text = proto_file(path);
  if (!text) throw std::out_of_range("no OpenAPI document " + path);
  nlohmann::json doc = nlohmann::json::parse(*text);
  // The shared endpoints (/healthz, /metrics, /openapi.json) are written once for all services.
  if (const std::string_view* shared_text = proto_file("openapi/shared.paths.json")) {
    const nlohmann::json shared = nlohmann::json::parse(*shared_text);
    doc["paths"].update(shared);
  }
  std::deque<std::string> todo;
  rewrite_refs(doc, "", todo);
  std::set<std::string> done;
  while (!todo.empty()) {
    std::string name = todo.front();
    todo.pop_front();
    if (!done.insert(name).second) continue;
    const std::string_view* schema_text = proto_file("schemas/" + name + ".schema.json");
    if (!schema_text) throw std::out_of_range("OpenAPI " + path + " refers to a missing schema " + name);
    nlohmann::json schema = nlohmann::json::parse(*schema_text);
    schema.erase("$schema");
    rewrite_refs(schema, name, todo);
    doc["components"]["schemas"][name] = std::move(schema);
  }
  return doc;
}

}  // namespace seampath::json
