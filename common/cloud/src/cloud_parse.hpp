#pragma once
// Internal to cloud_io: the per-format parsers and the small byte/text helpers they share.
// Parsers return raw coordinates in file units, non-finite ones included; cloud_io.cpp drops,
// counts and scales them in one place so that every format behaves the same.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"

namespace seampath::cloud::detail {

struct RawCloud {
  std::vector<geom::Vec3> points;
  std::vector<geom::Vec3> normals;  // empty or one per point
  std::size_t declared = 0;
  int grid_width = 0, grid_height = 0;  // an organised PCD's WIDTH × HEIGHT = points, else 0
};

using ParseResult = tl::expected<RawCloud, std::string>;

ParseResult parse_ply(std::string_view bytes);
ParseResult parse_pcd(std::string_view bytes);
ParseResult parse_xyz(std::string_view bytes);

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

inline std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    case Scalar::f64:
      return 8;
  }
  return 0;
}

// One value of type s at p (caller checked the bounds); `swap` for big-endian data on this
// little-endian host.
inline double read_scalar(const char* p, Scalar s, bool swap) {
  char b[8];
  const std::size_t n = scalar_size(s);
  std::memcpy(b, p, n);
  if (swap) {
    for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
  }
  auto get = [&b](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  switch (s) {
    case Scalar::i8:
      return get(std::int8_t{});
    case Scalar::u8:
      return get(std::uint8_t{});
    case Scalar::i16:
      return get(std::int16_t{});
    case Scalar::u16:
      return get(std::uint16_t{});
    case Scalar::i32:
      return get(std::int32_t{});
    case Scalar::u32:
      return get(std::uint32_t{});
    case Scalar::f32:
      return get(float{});
    case Scalar::f64:
      return get(double{});
  }
  return 0;
}

// Whitespace-separated tokens over a text body; `pos` advances past each token.
inline std::string_view next_token(std::string_view text, std::size_t& pos) {
  while (pos < text.size() && std::strchr(" \t\r\n,", text[pos]) != nullptr) ++pos;
  const std::size_t start = pos;
  while (pos < text.size() && std::strchr(" \t\r\n,", text[pos]) == nullptr) ++pos;
  return text.substr(start, pos - start);
}

// A decimal number, "nan"/"inf" accepted (they are dropped later, not a parse error).
inline std::optional<double> to_double(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc{} || end != token.data() + token.size() || token.empty()) return std::nullopt;
  return v;
}

// Splits off the next header line (without "\n" or "\r\n"); nullopt at the end of the bytes.
inline std::optional<std::string_view> next_line(std::string_view bytes, std::size_t& pos) {
  if (pos >= bytes.size()) return std::nullopt;
  const std::size_t nl = bytes.find('\n', pos);
  const std::size_t end = nl == std::string_view::npos ? bytes.size() : nl;
  std::string_view line = bytes.substr(pos, end - pos);
  pos = nl == std::string_view::npos ? bytes.size() : nl + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

// Words of a header line.
inline std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  for (auto t = next_token(line, pos); !t.empty(); t = next_token(line, pos)) out.push_back(t);
  return out;
}

}  // namespace seampath::cloud::detail
