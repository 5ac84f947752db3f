#include "seampath/geometry/units.hpp"

namespace seampath::geom {

std::optional<Units> parse_units(std::string_view text) {
  if (text == "mm") return Units::mm;
  if (text == "m") return Units::m;
  if (text == "in") return Units::in;
  return std::nullopt;
}

std::string_view to_string(Units units) {
  switch (units) {
    case Units::mm: return "mm";
    case Units::m: return "m";
    case Units::in: return "in";
  }
  return "mm";
}

double mm_per_unit(Units units) {
  switch (units) {
    case Units::mm: return 1.0;
    case Units::m: return 1000.0;
    case Units::in: return 25.4;
  }
  return 1.0;
}

}  // namespace seampath::geom
