// PLY reader for clouds: the "vertex" element's x y z (and nx ny nz) in ASCII or binary of either
// endianness. Elements before "vertex" (rare) are skipped entry by entry; elements after it, such
// as the Stanford scans' range_grid or faces, are never read at all.
#include <algorithm>
#include <array>
#include <cstring>

#include "cloud_parse.hpp"

namespace seampath::cloud::detail {
namespace {

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool is_list = false;
  Scalar count_type = Scalar::u8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> props;
};

std::optional<Scalar> ply_scalar(std::string_view t) {
  static constexpr std::array<std::pair<std::string_view, Scalar>, 16> names{
      {{"char", Scalar::i8},
       {"int8", Scalar::i8},
       {"uchar", Scalar::u8},
       {"uint8", Scalar::u8},
       {"short", Scalar::i16},
       {"int16", Scalar::i16},
       {"ushort", Scalar::u16},
       {"uint16", Scalar::u16},
       {"int", Scalar::i32},
       {"int32", Scalar::i32},
       {"uint", Scalar::u32},
       {"uint32", Scalar::u32},
       {"float", Scalar::f32},
       {"float32", Scalar::f32},
       {"double", Scalar::f64},
       {"float64", Scalar::f64}}};
  for (const auto& [n, s] : names) {
    if (n == t) return s;
  }
  return std::nullopt;
}

enum class Encoding { ascii, little, big };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // byte offset of the data
};

tl::expected<Header, std::string> parse_header(std::string_view bytes) {
  Header h;
  std::size_t pos = 0;
  if (next_line(bytes, pos) != std::optional<std::string_view>("ply")) {
    return tl::unexpected(std::string("PLY: missing 'ply' magic line"));
  }
  bool have_format = false;
  while (auto line = next_line(bytes, pos)) {
    const auto w = words(*line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (!have_format) return tl::unexpected(std::string("PLY: no format line"));
      h.body = pos;
      return h;
    }
    if (w[0] == "format" && w.size() >= 2) {
      have_format = true;
      if (w[1] == "ascii")
        h.encoding = Encoding::ascii;
      else if (w[1] == "binary_little_endian")
        h.encoding = Encoding::little;
      else if (w[1] == "binary_big_endian")
        h.encoding = Encoding::big;
      else
        return tl::unexpected("PLY: unknown format " + std::string(w[1]));
    } else if (w[0] == "element" && w.size() == 3) {
      const auto n = to_double(w[2]);
      if (!n || *n < 0 || *n > 1e12)
        return tl::unexpected("PLY: bad element count in '" + std::string(*line) + "'");
      h.elements.push_back({std::string(w[1]), static_cast<std::size_t>(*n), {}});
    } else if (w[0] == "property" && !h.elements.empty()) {
      Property p;
      const bool list = w.size() == 5 && w[1] == "list";
      const auto t = ply_scalar(w[list ? 3 : 1]);
      const auto ct = list ? ply_scalar(w[2]) : std::optional<Scalar>(Scalar::u8);
      if ((w.size() != 3 && !list) || !t || !ct) {
        return tl::unexpected("PLY: bad property line '" + std::string(*line) + "'");
      }
      h.elements.back().props.push_back({std::string(w.back()), *t, list, *ct});
    } else {
      return tl::unexpected("PLY: unexpected header line '" + std::string(*line) + "'");
    }
  }
  return tl::unexpected(std::string("PLY: no end_header"));
}

// Reads one property value (or a list, returning its first value) at the cursor.
class Cursor {
 public:
  Cursor(std::string_view data, Encoding e) : data_(data), enc_(e) {}

  std::optional<double> scalar(Scalar s) {
    if (enc_ == Encoding::ascii) return to_double(next_token(data_, pos_));
    if (pos_ + scalar_size(s) > data_.size()) return std::nullopt;
    const double v = read_scalar(data_.data() + pos_, s, enc_ == Encoding::big);
    pos_ += scalar_size(s);
    return v;
  }

  [[nodiscard]] std::size_t position() const { return pos_; }

  bool skip(const Property& p) {
    if (!p.is_list) return scalar(p.type).has_value();
    const auto n = scalar(p.count_type);
    if (!n || *n < 0) return false;
    for (std::size_t i = 0; i < static_cast<std::size_t>(*n); ++i) {
      if (!scalar(p.type)) return false;
    }
    return true;
  }

 private:
  std::string_view data_;
  Encoding enc_;
  std::size_t pos_ = 0;
};

int index_of(const Element& e, std::string_view a, std::string_view b) {
  for (std::size_t i = 0; i < e.props.size(); ++i) {
    if (!e.props[i].is_list && (e.props[i].name == a || e.props[i].name == b)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

// Binary little-endian vertices of scalar properties only (what scan and cad write): fixed-size
// records, each coordinate read at its offset — ~10× the generic per-property loop on a 1M-point
// scan. False (nothing read) when the element has a list property or its data is truncated, so
// the generic loop then reads it or names the bad vertex.
bool read_fixed_records(std::string_view body, const Element& e, const std::array<int, 6>& idx, bool normals,
                        RawCloud& raw) {
  std::vector<std::size_t> offset(e.props.size());
  std::size_t stride = 0;
  for (std::size_t k = 0; k < e.props.size(); ++k) {
    if (e.props[k].is_list) return false;
    offset[k] = stride;
    stride += scalar_size(e.props[k].type);
  }
  if (stride == 0 || body.size() / stride < e.count) return false;
  std::array<std::size_t, 6> at{};
  std::array<Scalar, 6> type{};
  for (std::size_t j = 0; j < (normals ? 6u : 3u); ++j) {
    at[j] = offset[static_cast<std::size_t>(idx[j])];
    type[j] = e.props[static_cast<std::size_t>(idx[j])].type;
  }
  const bool all_f32 = std::all_of(type.begin(), type.begin() + (normals ? 6 : 3), [](Scalar t) { return t == Scalar::f32; });
  auto get = [&](const char* rec, std::size_t j) {
    if (all_f32) {
      float v;
      std::memcpy(&v, rec + at[j], sizeof v);
      return static_cast<double>(v);
    }
    return read_scalar(rec + at[j], type[j], false);
  };
  raw.points.resize(e.count);
  if (normals) raw.normals.resize(e.count);
  const char* rec = body.data();
  for (std::size_t i = 0; i < e.count; ++i, rec += stride) {
    raw.points[i] = geom::Vec3(get(rec, 0), get(rec, 1), get(rec, 2));
    if (normals) raw.normals[i] = geom::Vec3(get(rec, 3), get(rec, 4), get(rec, 5));
  }
  return true;
}

}  // namespace

ParseResult parse_ply(std::string_view bytes) {
  auto header = parse_header(bytes);
  if (!header) return tl::unexpected(header.error());
  Cursor cur(bytes.substr(header->body), header->encoding);
  for (const Element& e : header->elements) {
    if (e.name != "vertex") {
      if (e.props.empty()) continue;  // no data to skip (and no endless loop over a huge count)
      for (std::size_t i = 0; i < e.count; ++i) {
        for (const Property& p : e.props) {
          if (!cur.skip(p)) return tl::unexpected("PLY: truncated element " + e.name);
        }
      }
      continue;
    }
    const std::array<int, 6> idx{index_of(e, "x", "x"),         index_of(e, "y", "y"),
                                 index_of(e, "z", "z"),         index_of(e, "nx", "normal_x"),
                                 index_of(e, "ny", "normal_y"), index_of(e, "nz", "normal_z")};
    if (idx[0] < 0 || idx[1] < 0 || idx[2] < 0) {
      return tl::unexpected(std::string("PLY: vertex element lacks x, y or z"));
    }
    const bool normals = idx[3] >= 0 && idx[4] >= 0 && idx[5] >= 0;
    RawCloud raw;
    raw.declared = e.count;
    // Every vertex takes at least one byte, so a lying count cannot force a huge reservation.
    const std::size_t expected = std::min(e.count, bytes.size());
    raw.points.reserve(expected);
    if (normals) raw.normals.reserve(expected);
    if (header->encoding == Encoding::little && read_fixed_records(bytes.substr(header->body + cur.position()), e, idx, normals, raw))
      return raw;
    std::vector<double> values(e.props.size(), 0.0);
    for (std::size_t i = 0; i < e.count; ++i) {
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        // A list in a vertex (unusual) is skipped; only scalar properties carry coordinates.
        const auto v = p.is_list ? (cur.skip(p) ? std::optional<double>(0.0) : std::nullopt)
                                 : cur.scalar(p.type);
        if (!v)
          return tl::unexpected("PLY: vertex " + std::to_string(i) + " truncated or malformed");
        values[k] = *v;
      }
      raw.points.emplace_back(values[idx[0]], values[idx[1]], values[idx[2]]);
      if (normals) raw.normals.emplace_back(values[idx[3]], values[idx[4]], values[idx[5]]);
    }
    return raw;
  }
  return tl::unexpected(std::string("PLY: no vertex element"));
}

}  // namespace seampath::cloud::detail
