#include "names.hpp"

#include <algorithm>
#include <array>
#include <cctype>

namespace seampath::programs {
namespace {

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

template <std::size_t N>
bool in(const std::array<std::string_view, N>& words, std::string_view name) {
  const std::string u = upper(name);
  return std::find(words.begin(), words.end(), u) != words.end();
}

// RAPID reserved words (RAPID overview, "Reserved words").
constexpr auto kRapidReserved = std::to_array<std::string_view>({
    "ALIAS", "AND", "BACKWARD", "CASE", "CONNECT", "CONST", "DEFAULT", "DIV", "DO", "ELSE", "ELSEIF",
    "ENDFOR", "ENDFUNC", "ENDIF", "ENDMODULE", "ENDPROC", "ENDRECORD", "ENDTEST", "ENDTRAP", "ENDWHILE",
    "ERROR", "EXIT", "FALSE", "FOR", "FROM", "FUNC", "GOTO", "IF", "INOUT", "LOCAL", "MOD", "MODULE",
    "NOSTEPIN", "NOT", "NOVIEW", "OR", "PERS", "PROC", "RAISE", "READONLY", "RECORD", "RETRY", "RETURN",
    "STEP", "SYSMODULE", "TEST", "THEN", "TO", "TRAP", "TRUE", "TRYNEXT", "UNDO", "VAR", "VIEWONLY",
    "WHILE", "XOR"});

// KRL keywords a program, frame or data name could collide with.
constexpr auto kKrlReserved = std::to_array<std::string_view>({
    "AND", "ANIN", "ANOUT", "B_AND", "B_EXOR", "B_NOT", "B_OR", "BRAKE", "CASE", "CIRC", "CONTINUE",
    "DECL", "DEF", "DEFAULT", "DEFDAT", "DEFFCT", "ELSE", "END", "ENDDAT", "ENDFCT", "ENDFOR", "ENDIF",
    "ENDLOOP", "ENDSWITCH", "ENDWHILE", "EXIT", "EXOR", "FOR", "GLOBAL", "GOTO", "IF", "INTERRUPT",
    "LIN", "LOOP", "NOT", "OR", "PTP", "REPEAT", "SWITCH", "WHILE"});

bool matches_generated(std::string_view lower_name, std::string_view prefix, bool numbered) {
  for (std::string_view role : {"approach", "weld", "retreat", "transit"}) {
    const std::string stem = std::string(prefix) + std::string(role);
    if (!lower_name.starts_with(stem)) continue;
    const std::string_view rest = lower_name.substr(stem.size());
    if (!numbered && rest.empty()) return true;
    if (numbered && !rest.empty() && std::all_of(rest.begin(), rest.end(), is_digit)) return true;
  }
  return false;
}

}  // namespace

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::optional<std::string> identifier_problem(std::string_view name, std::size_t max_length) {
  if (name.empty()) return "must not be empty";
  if (!is_letter(name.front())) return "must start with a letter";
  for (char c : name)
    if (!is_letter(c) && !is_digit(c) && c != '_') return "may hold only letters, digits and '_'";
  if (name.size() > max_length) return "must have at most " + std::to_string(max_length) + " characters";
  return std::nullopt;
}

bool is_rapid_reserved(std::string_view name) { return in(kRapidReserved, name); }
bool is_krl_reserved(std::string_view name) { return in(kKrlReserved, name); }

bool is_generated_name(std::string_view name) {
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return matches_generated(lower, "p", true) || matches_generated(lower, "x", true) ||
         matches_generated(lower, "v", false) || matches_generated(lower, "z", false);
}

}  // namespace seampath::programs
