#include "seampath/cloud/cloud_io.hpp"

#include <cmath>

#include "cloud_parse.hpp"

namespace seampath::cloud {
namespace {

bool starts_with_word(std::string_view s, std::string_view w) { return s.substr(0, w.size()) == w; }

// Drops non-finite points, scales to mm, and keeps normals only if all kept ones are usable;
// an organised cloud's grid maps each cell to its kept point (or −1). In place: the raw arrays
// become the result (a 1M-point cloud is 48 MB: a second copy cost more than the parse).
tl::expected<CloudRead, CloudError> finish(detail::RawCloud raw, CloudFormat format,
                                           double mm_per_unit) {
  CloudRead out;
  out.format = format;
  out.declared_points = raw.declared;
  const bool has_normals = !raw.normals.empty() && raw.normals.size() == raw.points.size();
  bool normals_ok = has_normals;
  std::vector<geom::Vec3>& points = out.cloud.points;
  std::vector<geom::Vec3>& normals = out.cloud.normals;
  points = std::move(raw.points);
  if (has_normals) normals = std::move(raw.normals);
  if (raw.grid_height > 0) {
    out.grid = OrganisedGrid{raw.grid_width, raw.grid_height, {}};
    out.grid->cells.reserve(points.size());
  }
  std::size_t kept_count = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool kept = points[i].allFinite();
    if (out.grid) out.grid->cells.push_back(kept ? std::int32_t(kept_count) : -1);
    if (!kept) {
      ++out.dropped_non_finite;
      continue;
    }
    points[kept_count] = mm_per_unit == 1.0 ? points[i] : geom::Vec3(points[i] * mm_per_unit);
    if (normals_ok) {
      const geom::Vec3 n = normals[i];
      const double norm2 = n.squaredNorm();
      if (!std::isfinite(norm2) || norm2 < 1e-24) normals_ok = false;
      else normals[kept_count] = std::abs(norm2 - 1) > 1e-12 ? geom::Vec3(n / std::sqrt(norm2)) : n;
    }
    ++kept_count;
  }
  points.resize(kept_count);
  if (normals_ok) normals.resize(kept_count);
  else normals.clear();
  if (points.empty()) {
    return tl::unexpected(CloudError{
        CloudErrorKind::no_points,
        "no finite points (" + std::to_string(out.dropped_non_finite) + " non-finite dropped)"});
  }
  return out;
}

}  // namespace

CloudFormat detect_format(std::string_view bytes) {
  if (starts_with_word(bytes, "ply")) return CloudFormat::ply;
  // PCD files open with a comment line, or directly with one of the header keywords.
  for (std::string_view key : {"# .PCD", "VERSION", "FIELDS"}) {
    if (starts_with_word(bytes, key)) return CloudFormat::pcd;
  }
  return CloudFormat::xyz;
}

tl::expected<CloudRead, CloudError> read_cloud(std::string_view bytes, CloudFormat fmt,
                                               double mm_per_unit) {
  if (bytes.empty()) return tl::unexpected(CloudError{CloudErrorKind::empty, "no bytes"});
  if (!(std::isfinite(mm_per_unit) && mm_per_unit > 0)) {
    return tl::unexpected(CloudError{CloudErrorKind::parse, "mm_per_unit must be > 0"});
  }
  if (fmt == CloudFormat::detect) fmt = detect_format(bytes);
  detail::ParseResult raw = fmt == CloudFormat::ply   ? detail::parse_ply(bytes)
                            : fmt == CloudFormat::pcd ? detail::parse_pcd(bytes)
                                                      : detail::parse_xyz(bytes);
  if (!raw) return tl::unexpected(CloudError{CloudErrorKind::parse, std::move(raw.error())});
  return finish(std::move(*raw), fmt, mm_per_unit);
}

namespace detail {

// One point per line: "x y z" or "x y z nx ny nz" (spaces, tabs or commas), the same column
// count on every line; blank lines and '#' comments are skipped.
ParseResult parse_xyz(std::string_view bytes) {
  RawCloud raw;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::size_t columns = 0;
  while (auto line = next_line(bytes, pos)) {
    ++line_no;
    const std::size_t hash = line->find('#');
    const std::vector<std::string_view> tok = words(line->substr(0, hash));
    if (tok.empty()) continue;
    if (tok.size() != 3 && tok.size() != 6) {
      return tl::unexpected("line " + std::to_string(line_no) + ": expected 3 or 6 numbers, got " +
                            std::to_string(tok.size()));
    }
    if (columns == 0) columns = tok.size();
    if (tok.size() != columns) {
      return tl::unexpected("line " + std::to_string(line_no) + ": column count changed");
    }
    double v[6];
    for (std::size_t k = 0; k < tok.size(); ++k) {
      const auto d = to_double(tok[k]);
      if (!d) return tl::unexpected("line " + std::to_string(line_no) + ": not a number");
      v[k] = *d;
    }
    raw.points.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) raw.normals.emplace_back(v[3], v[4], v[5]);
  }
  raw.declared = raw.points.size();
  return raw;
}

}  // namespace detail
}  // namespace seampath::cloud
