#pragma once
// Private to mesh loading: the only file that talks to assimp.
#include <string>
#include <string_view>

#include <tl/expected.hpp>

#include "seampath/mesh/mesh_loading.hpp"
#include "seampath/geometry/types.hpp"

namespace seampath::mesh::detail {

// Parses bytes with assimp (hint: a file extension such as "stl", or empty to let assimp
// detect the format) and returns every triangle of every mesh instance in the scene graph,
// node transforms applied and coordinates multiplied by scale, not yet welded. Fills
// report.input_vertices and .input_triangles and adds a warning for skipped points/lines.
// Errors: parse_error, too_many_triangles (checked on assimp's counts, before copying),
// non_finite.
tl::expected<geom::TriangleMesh, LoadError> import_scene(std::string_view bytes, const std::string& hint,
                                                         double scale, std::size_t max_triangles,
                                                         MeshReport& report);

}  // namespace seampath::mesh::detail
