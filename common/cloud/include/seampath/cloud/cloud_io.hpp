#pragma once
// Cloud ingestion (DESIGN.md §1: clouds arrive as artifacts; §2: everything in millimetres).
// Reads PLY (ASCII or binary, either endianness), PCD (ascii, binary, binary_compressed) and
// XYZ text from memory, drops non-finite points and scales to mm. No PCL types leak out.
// An organised PCD keeps its grid, so that its scanned mesh can be triangulated (organised_mesh).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/cloud/organised_grid.hpp"

namespace seampath::cloud {

enum class CloudFormat { detect, ply, pcd, xyz };

enum class CloudErrorKind {
  empty,      // no bytes at all
  parse,      // malformed header or body (message says where)
  no_points,  // well-formed, but not one finite point
};

struct CloudError {
  CloudErrorKind kind = CloudErrorKind::parse;
  std::string message;
};

struct CloudRead {
  geom::PointCloud cloud;              // millimetres; normals only when every kept one is finite
  std::size_t dropped_non_finite = 0;  // points with a NaN/Inf coordinate, not in `cloud`
  std::size_t declared_points = 0;     // header count (PLY/PCD) or data lines (XYZ)
  CloudFormat format = CloudFormat::detect;  // the format actually read
  // PCD with HEIGHT > 1 and WIDTH × HEIGHT points only: each kept point's cell, dropped ones −1.
  std::optional<OrganisedGrid> grid;
};

// `mm_per_unit` scales coordinates (1000 for files in metres, 1 for files in mm); normals are
// directions and are only re-normalised. A normal that is missing, zero or non-finite for any
// kept point discards all normals, so that callers re-estimate them consistently
// (cloud::estimate_normals, normals.hpp) instead of mixing read and estimated ones.
tl::expected<CloudRead, CloudError> read_cloud(std::string_view bytes, CloudFormat fmt,
                                               double mm_per_unit);

// What `detect` picks: "ply" magic, a PCD header keyword, otherwise XYZ text.
CloudFormat detect_format(std::string_view bytes);

}  // namespace seampath::cloud
