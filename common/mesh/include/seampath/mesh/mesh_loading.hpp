#pragma once
// Step 1 of the method: a CAD mesh from bytes (assimp), welded, cleaned and scaled to mm. Shared
// by cad (CAD models) and the services that load a scanned mesh (scan, registration).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/geometry/units.hpp"

namespace seampath::mesh {

struct LoadOptions {
  std::string format{};  // "stl", "obj", "ply", "gltf", "glb", "off", "3mf"; empty: detect from the bytes
  geom::Units units = geom::Units::mm;
  std::size_t max_triangles = 5'000'000;
};

struct MeshReport {
  std::size_t input_vertices = 0;
  std::size_t input_triangles = 0;
  std::size_t vertices = 0;             // after welding
  std::size_t triangles = 0;            // after dropping degenerate ones
  std::size_t dropped_triangles = 0;    // degenerate (zero area or repeated vertex)
  std::size_t boundary_edges = 0;       // edges with one triangle: the mesh is open
  std::size_t non_manifold_edges = 0;   // edges with more than two triangles
  std::vector<std::string> warnings;    // human-readable, one per finding above that is non-zero
};

struct LoadedMesh {
  geom::TriangleMesh mesh;  // vertices in mm, unit face normals
  MeshReport report;
};

enum class LoadErrorCode { empty_input, unsupported_format, parse_error, no_triangles, non_finite, too_many_triangles };

struct LoadError {
  LoadErrorCode code;
  std::string message;
};

tl::expected<LoadedMesh, LoadError> load_mesh(std::string_view bytes, const LoadOptions& options);

// True for the format names LoadOptions::format takes ("stl", "obj", "ply", "gltf", "glb", "off", "3mf").
bool is_mesh_format(std::string_view format);
// "model/stl" → "stl", "model/gltf-binary" → "glb", …; empty when the type names no mesh format.
std::string format_from_media_type(std::string_view media_type);

}  // namespace seampath::mesh
