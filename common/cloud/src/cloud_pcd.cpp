// PCD reader, header parsed here. Data "ascii" and "binary" are decoded directly;
// "binary_compressed" is LZF-decompressed with liblzf (PCL writes Marc Lehmann's LZF format), so
// no PCDReader, no temporary file and no PCL library at all.
#include <array>

#include <lzf.h>

#include "cloud_parse.hpp"

namespace seampath::cloud::detail {
namespace {

struct Field {
  std::string name;
  Scalar type = Scalar::f32;
  std::size_t count = 1;
  std::size_t offset = 0;  // within a point (binary) or column index (ascii)
};

std::optional<Scalar> pcd_scalar(char type, std::size_t size) {
  if (type == 'F')
    return size == 4   ? std::optional(Scalar::f32)
           : size == 8 ? std::optional(Scalar::f64)
                       : std::nullopt;
  const bool u = type == 'U';
  if (type != 'U' && type != 'I') return std::nullopt;
  switch (size) {
    case 1:
      return u ? Scalar::u8 : Scalar::i8;
    case 2:
      return u ? Scalar::u16 : Scalar::i16;
    case 4:
      return u ? Scalar::u32 : Scalar::i32;
    default:
      return std::nullopt;
  }
}

struct Header {
  std::vector<Field> fields;
  std::size_t width = 0, height = 1;
  std::size_t points = 0;
  std::string data;
  std::size_t body = 0;
};

tl::expected<Header, std::string> parse_header(std::string_view bytes) {
  Header h;
  std::vector<std::string_view> names, sizes, types, counts;
  bool have_points = false;
  std::size_t pos = 0;
  while (auto line = next_line(bytes, pos)) {
    const auto w = words(*line);
    if (w.empty() || w[0].front() == '#') continue;
    const std::vector<std::string_view> rest(w.begin() + 1, w.end());
    auto number = [&](std::size_t& out) {
      const auto v = rest.empty() ? std::nullopt : to_double(rest[0]);
      if (!v || *v < 0 || *v > 1e12) return false;  // also keeps size_t products from overflowing
      out = static_cast<std::size_t>(*v);
      return true;
    };
    bool ok = true;
    if (w[0] == "FIELDS")
      names = rest;
    else if (w[0] == "SIZE")
      sizes = rest;
    else if (w[0] == "TYPE")
      types = rest;
    else if (w[0] == "COUNT")
      counts = rest;
    else if (w[0] == "WIDTH")
      ok = number(h.width);
    else if (w[0] == "HEIGHT")
      ok = number(h.height);
    else if (w[0] == "POINTS")
      ok = have_points = number(h.points);
    else if (w[0] == "DATA" && rest.size() == 1) {
      h.data = std::string(rest[0]);
      h.body = pos;
      break;
    } else if (w[0] != "VERSION" && w[0] != "VIEWPOINT") {
      return tl::unexpected("PCD: unexpected header line '" + std::string(*line) + "'");
    }
    if (!ok) return tl::unexpected("PCD: bad number in '" + std::string(*line) + "'");
  }
  if (h.data.empty()) return tl::unexpected(std::string("PCD: no DATA line"));
  if (counts.empty()) counts.assign(names.size(), "1");
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    return tl::unexpected(std::string("PCD: FIELDS, SIZE, TYPE and COUNT disagree"));
  }
  if (!have_points) h.points = h.width * h.height;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto size = to_double(sizes[i]);
    const auto count = to_double(counts[i]);
    const auto type = size && types[i].size() == 1
                          ? pcd_scalar(types[i][0], static_cast<std::size_t>(*size))
                          : std::nullopt;
    if (!type || !count || *count < 1) {
      return tl::unexpected("PCD: bad SIZE/TYPE/COUNT for field " + std::string(names[i]));
    }
    h.fields.push_back({std::string(names[i]), *type, static_cast<std::size_t>(*count), offset});
    offset += scalar_size(*type) * h.fields.back().count;
  }
  return h;
}

const Field* find(const Header& h, std::string_view a, std::string_view b) {
  for (const Field& f : h.fields) {
    if (f.name == a || f.name == b) return &f;
  }
  return nullptr;
}

}  // namespace

ParseResult parse_pcd(std::string_view bytes) {
  auto h = parse_header(bytes);
  if (!h) return tl::unexpected(h.error());
  const std::array<const Field*, 6> f{find(*h, "x", "x"),         find(*h, "y", "y"),
                                      find(*h, "z", "z"),         find(*h, "normal_x", "nx"),
                                      find(*h, "normal_y", "ny"), find(*h, "normal_z", "nz")};
  if (!f[0] || !f[1] || !f[2]) return tl::unexpected(std::string("PCD: no x, y, z fields"));
  const bool normals = f[3] && f[4] && f[5];
  std::size_t stride = 0;
  for (const Field& fd : h->fields) stride += scalar_size(fd.type) * fd.count;
  const std::string_view body = bytes.substr(h->body);
  const std::size_t n = h->points;

  // Size checks before any allocation: a hostile header must not make us allocate terabytes.
  // An ASCII value takes at least 2 bytes ("0 "); binary data exactly `stride` per point.
  const bool ascii = h->data == "ascii";
  if (ascii ? n * h->fields.size() > body.size() / 2 + 1
            : h->data == "binary" && n * stride > body.size()) {
    return tl::unexpected(std::string("PCD: data shorter than POINTS × fields"));
  }
  RawCloud raw;
  raw.declared = n;
  // HEIGHT rows of WIDTH points, NaN holes included, is how PCL writes a sensor's organised
  // cloud; the bounds keep the product exact and the cells within int32.
  if (h->height > 1 && h->width <= n && h->height <= n && h->width * h->height == n &&
      n <= std::size_t(INT32_MAX)) {
    raw.grid_width = static_cast<int>(h->width);
    raw.grid_height = static_cast<int>(h->height);
  }
  raw.points.resize(n);
  if (normals) raw.normals.resize(n);
  // value(i, k): coordinate k (x y z nx ny nz) of point i, in whichever layout the data uses.
  auto store = [&](auto&& value) {
    for (std::size_t i = 0; i < n; ++i) {
      raw.points[i] = {value(i, f[0]), value(i, f[1]), value(i, f[2])};
      if (normals) raw.normals[i] = {value(i, f[3]), value(i, f[4]), value(i, f[5])};
    }
  };

  if (ascii) {
    // Columns in order, COUNT values per field; a value index per field start.
    std::vector<std::size_t> column(h->fields.size());
    std::size_t cols = 0;
    for (std::size_t k = 0; k < h->fields.size(); ++k) {
      column[k] = cols;
      cols += h->fields[k].count;
    }
    std::vector<double> values(n * cols);
    std::size_t pos = 0;
    for (std::size_t j = 0; j < values.size(); ++j) {
      const auto v = to_double(next_token(body, pos));
      if (!v)
        return tl::unexpected("PCD: bad or missing value in point " + std::to_string(j / cols));
      values[j] = *v;
    }
    store([&](std::size_t i, const Field* fd) {
      return values[i * cols + column[static_cast<std::size_t>(fd - h->fields.data())]];
    });
  } else if (h->data == "binary") {
    store([&](std::size_t i, const Field* fd) {
      return read_scalar(body.data() + i * stride + fd->offset, fd->type, false);
    });
  } else if (h->data == "binary_compressed") {
    std::uint32_t sizes[2];  // compressed, uncompressed
    if (body.size() < sizeof sizes)
      return tl::unexpected(std::string("PCD: compressed header truncated"));
    std::memcpy(sizes, body.data(), sizeof sizes);
    if (body.size() < sizeof sizes + sizes[0] || sizes[1] != n * stride) {
      return tl::unexpected(std::string("PCD: compressed sizes inconsistent"));
    }
    std::string plain(sizes[1], '\0');
    if (n > 0 && lzf_decompress(body.data() + sizeof sizes, sizes[0], plain.data(), sizes[1]) != sizes[1]) {
      return tl::unexpected(std::string("PCD: LZF decompression failed"));
    }
    // Decompressed data is field-major: all values of field 0, then of field 1, ...
    store([&](std::size_t i, const Field* fd) {
      const std::size_t field_size = scalar_size(fd->type) * fd->count;
      return read_scalar(plain.data() + fd->offset * n + i * field_size, fd->type, false);
    });
  } else {
    return tl::unexpected("PCD: unknown DATA " + h->data);
  }
  return raw;
}

}  // namespace seampath::cloud::detail
