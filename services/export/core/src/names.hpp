#pragma once
// Identifiers of the robot languages: which user names each accepts, and the names the writers
// generate themselves (so that a user name cannot shadow one of them).
#include <optional>
#include <string>
#include <string_view>

namespace seampath::programs {

inline constexpr std::size_t kMaxRapidName = 32;  // RAPID identifiers
inline constexpr std::size_t kMaxKrlName = 24;    // KRL identifiers (and .src/.dat file names)
inline constexpr std::size_t kMaxLsName = 36;     // FANUC program names (R-30iB)

// Why `name` is no identifier (letter first, then letters, digits, '_'; at most `max_length`),
// or nullopt when it is one.
[[nodiscard]] std::optional<std::string> identifier_problem(std::string_view name, std::size_t max_length);
[[nodiscard]] bool is_rapid_reserved(std::string_view name);  // case-insensitive
[[nodiscard]] bool is_krl_reserved(std::string_view name);
// Names of the shape the writers generate: pWeld2, XAPPROACH1, vRetreat, zTransit, …
[[nodiscard]] bool is_generated_name(std::string_view name);

[[nodiscard]] std::string upper(std::string_view s);

}  // namespace seampath::programs
