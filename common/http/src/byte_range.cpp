#include "seampath/http/byte_range.hpp"

#include <charconv>

namespace seampath::http {
namespace {

std::optional<std::uint64_t> parse_u64(std::string_view s) {
  if (s.empty()) return std::nullopt;
  std::uint64_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

RangeRequest parse_range(std::optional<std::string_view> header, std::uint64_t size) {
  RangeRequest full;
  if (!header) return full;
  std::string_view spec = *header;
  if (!spec.starts_with("bytes=")) return full;
  spec.remove_prefix(6);
  if (spec.find(',') != std::string_view::npos) return full;
  const std::size_t dash = spec.find('-');
  if (dash == std::string_view::npos) return full;
  const std::string_view first = spec.substr(0, dash), last = spec.substr(dash + 1);

  RangeRequest out;
  out.kind = RangeKind::partial;
  if (first.empty()) {  // suffix: the last N bytes
    auto n = parse_u64(last);
    if (!n) return full;
    if (*n == 0 || size == 0) return {RangeKind::unsatisfiable, {}};
    out.range.length = std::min(*n, size);
    out.range.offset = size - out.range.length;
    return out;
  }
  auto start = parse_u64(first);
  if (!start) return full;
  if (*start >= size) return {RangeKind::unsatisfiable, {}};
  std::optional<std::uint64_t> end = last.empty() ? std::optional<std::uint64_t>(size ? size - 1 : 0)
                                                  : parse_u64(last);
  if (!end || *end < *start) return full;
  out.range.offset = *start;
  out.range.length = std::min(*end, size - 1) - *start + 1;
  return out;
}

}  // namespace seampath::http
