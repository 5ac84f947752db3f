#pragma once
// Length units of files from outside (DESIGN.md §2: everything inside is millimetres): meshes,
// clouds and poses name theirs, and are scaled to mm once, where they are read.
#include <optional>
#include <string_view>

namespace seampath::geom {

enum class Units { mm, m, in };

// "mm", "m", "in" (anything else: nullopt); and the factor from those units to mm.
std::optional<Units> parse_units(std::string_view text);
std::string_view to_string(Units units);
double mm_per_unit(Units units);

}  // namespace seampath::geom
