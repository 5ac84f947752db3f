#include "seampath/json/schema.hpp"

#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "seampath/proto_json/embedded.hpp"

namespace seampath::json {
namespace {

constexpr std::string_view kSchemaDir = "schemas/";
constexpr std::size_t kMaxReportedErrors = 20;

// (Appends rather than operator+: GCC 12 warns falsely (-Wrestrict) on "literal" + string.)
std::string schema_path(std::string_view name) {
  std::string path(kSchemaDir);
  path += name;
  return path;
}

nlohmann::json load_schema_file(std::string_view name) {
  const std::string_view* text = proto_file(schema_path(name));
  if (!text) throw std::out_of_range("unknown schema: " + std::string(name));
  return nlohmann::json::parse(*text);
}

// valijson reports a path as {"<root>", "[scans]", "[0]"}; turn it into "/scans/0".
std::string to_pointer(const std::vector<std::string>& context) {
  std::string out;
  for (const auto& part : context) {
    if (part.size() >= 2 && part.front() == '[' && part.back() == ']') {
      out += '/';
      out += pointer_segment(part.substr(1, part.size() - 2));
    }
  }
  return out;
}

// valijson reports a missing or an unexpected property at its parent object, naming it last in
// the message ("Missing required property 'ids'."); point at the property itself.
std::optional<std::string> named_property(std::string_view d) {
  const bool names_one = d.starts_with("Missing required property") ||
                         d.find("'additionalProperties' constraints") != std::string_view::npos;
  if (!names_one) return std::nullopt;
  if (d.ends_with('.')) d.remove_suffix(1);
  if (!d.ends_with('\'')) return std::nullopt;
  d.remove_suffix(1);
  const std::size_t open = d.rfind('\'');
  if (open == std::string_view::npos) return std::nullopt;
  return std::string(d.substr(open + 1));
}

FieldError to_field_error(const valijson::ValidationResults::Error& e) {
  FieldError f{to_pointer(e.context), e.description};
  if (auto name = named_property(e.description)) {
    f.pointer += '/';
    f.pointer += pointer_segment(*name);
  }
  return f;
}

}  // namespace

const std::string_view* proto_file(std::string_view path) {
  const auto& files = proto_json::files();
  auto it = files.find(path);
  return it == files.end() ? nullptr : &it->second;
}

struct SchemaRegistry::Impl {
  mutable std::mutex mutex;
  mutable std::map<std::string, std::unique_ptr<valijson::Schema>, std::less<>> parsed;

  const valijson::Schema& get(std::string_view name) const {
    std::lock_guard lock(mutex);
    if (auto it = parsed.find(name); it != parsed.end()) return *it->second;
    nlohmann::json doc = load_schema_file(name);
    auto schema = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(
        adapter, *schema,
        [](const std::string& uri) -> const nlohmann::json* {
          return new nlohmann::json(load_schema_file(uri));
        },
        [](const nlohmann::json* d) { delete d; });
    return *parsed.emplace(std::string(name), std::move(schema)).first->second;
  }
};

SchemaRegistry::SchemaRegistry() : impl_(std::make_unique<Impl>()) {}
SchemaRegistry::~SchemaRegistry() = default;

const SchemaRegistry& SchemaRegistry::embedded() {
  static const SchemaRegistry registry;
  return registry;
}

bool SchemaRegistry::has(std::string_view name) const {
  return proto_file(schema_path(name)) != nullptr;
}

std::vector<FieldError> SchemaRegistry::validate(std::string_view name, const nlohmann::json& doc) const {
  const valijson::Schema& schema = impl_->get(name);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  std::vector<FieldError> errors;
  if (validator.validate(schema, adapter, &results)) return errors;
  valijson::ValidationResults::Error e;
  while (errors.size() < kMaxReportedErrors && results.popError(e)) errors.push_back(to_field_error(e));
  if (errors.empty()) errors.push_back({"", "the document does not match schema " + std::string(name)});
  return errors;
}

}  // namespace seampath::json
