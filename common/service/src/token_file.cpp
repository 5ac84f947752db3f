#include "seampath/service/token_file.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace seampath::service {
namespace {

bool known_role(std::string_view role) { return role == "operator" || role == "viewer"; }

// Printable ASCII without spaces: what fits an Authorization header unquoted.
bool valid_token(std::string_view token) {
  if (token.empty()) return false;
  for (char c : token) {
    if (c <= 32 || c >= 127) return false;
  }
  return true;
}

tl::expected<void, std::string> add(TokenRoles& out, const std::string& token, const std::string& role, int line) {
  const std::string where = line > 0 ? " (line " + std::to_string(line) + ")" : "";
  if (!valid_token(token)) return tl::make_unexpected("invalid token" + where);
  if (!known_role(role)) return tl::make_unexpected("unknown role '" + role + "'" + where + "; roles are operator and viewer");
  if (!out.emplace(token, role).second) return tl::make_unexpected("token listed twice" + where);
  return {};
}

}  // namespace

tl::expected<TokenRoles, std::string> parse_token_roles(std::string_view text) {
  TokenRoles out;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{') {
    auto doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return tl::make_unexpected(std::string("not a JSON object"));
    for (const auto& [token, role] : doc.items()) {
      if (!role.is_string()) return tl::make_unexpected("the role of a token must be a string");
      if (auto ok = add(out, token, role.get<std::string>(), 0); !ok) return tl::make_unexpected(ok.error());
    }
  } else {
    std::istringstream lines{std::string(text)};
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream fields(line);
      std::string token, role, extra;
      if (!(fields >> token)) continue;
      if (!(fields >> role) || (fields >> extra)) {
        return tl::make_unexpected("line " + std::to_string(n) + ": expected '<token> <role>'");
      }
      if (auto ok = add(out, token, role, n); !ok) return tl::make_unexpected(ok.error());
    }
  }
  if (out.empty()) return tl::make_unexpected(std::string("no tokens in the file"));
  return out;
}

tl::expected<TokenRoles, std::string> load_token_roles(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return tl::make_unexpected("cannot read " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  auto parsed = parse_token_roles(text.str());
  if (!parsed) return tl::make_unexpected(file.string() + ": " + parsed.error());
  return parsed;
}

}  // namespace seampath::service
