#pragma once
// Bearer tokens with roles from a file (--tokens-file): either a JSON object
// {"<token>": "<role>", …} or lines "<token> <role>" (blank lines and '#' comments ignored).
// Roles: "operator" (submit and cancel jobs, upload artifacts) and "viewer" (read).
#include <filesystem>
#include <map>
#include <string>

#include <tl/expected.hpp>

namespace seampath::service {

using TokenRoles = std::map<std::string, std::string, std::less<>>;

tl::expected<TokenRoles, std::string> load_token_roles(const std::filesystem::path& file);
tl::expected<TokenRoles, std::string> parse_token_roles(std::string_view text);

}  // namespace seampath::service
