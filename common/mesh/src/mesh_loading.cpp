// Step 1 of the method (paper §3): the CAD model as a clean triangle mesh in millimetres.
// Format names and detection live here; assimp in mesh_import.cpp; welding in mesh_cleaning.cpp.
#include "seampath/mesh/mesh_loading.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <utility>

#include "mesh_cleaning.hpp"
#include "mesh_import.hpp"

namespace seampath::mesh {

namespace {

constexpr std::array<std::string_view, 7> kFormats = {"stl", "obj", "ply", "gltf", "glb", "off", "3mf"};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool istarts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && lower(s.substr(0, prefix.size())) == prefix;
}

// The first line that is neither blank nor a '#' comment, and its first word.
std::string first_word(std::string_view text) {
  while (!text.empty()) {
    const auto eol = text.find('\n');
    const std::string_view line = trim(text.substr(0, eol));
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    if (line.empty() || line.front() == '#') continue;
    return lower(line.substr(0, line.find_first_of(" \t")));
  }
  return {};
}

// A binary STL is an 80-byte header, a uint32 count and 50 bytes per triangle; assimp reads
// the bytes as binary exactly when the size matches, whatever the header says.
std::optional<std::uint32_t> binary_stl_count(std::string_view b) {
  if (b.size() < 84) return std::nullopt;
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, sizeof n);  // little-endian on every target we build for
  if (84 + 50 * std::uint64_t{n} != b.size()) return std::nullopt;
  return n;
}

// assimp recognises most formats by content, but not a binary STL whose header lacks "solid"
// or "STL", and OBJ only by a loose token search; so name what the bytes plainly are, and leave
// the rest (empty result) to assimp's own detection.
std::string detect_format(std::string_view b) {
  if (binary_stl_count(b)) return "stl";
  if (b.starts_with("glTF")) return "glb";
  if (b.starts_with("PK\x03\x04")) return "3mf";  // a zip container; 3MF is the one we read
  std::string_view text = b.starts_with("\xEF\xBB\xBF") ? b.substr(3) : b;  // UTF-8 BOM
  text = trim(text.substr(0, std::min<std::size_t>(text.size(), 4096)));
  if (istarts_with(text, "ply") && (text.size() == 3 || std::isspace(static_cast<unsigned char>(text[3])))) return "ply";
  if (istarts_with(text, "solid")) return "stl";
  if (text.starts_with("{")) return "gltf";
  const std::string word = first_word(text);
  if (word.size() >= 3 && word.ends_with("off")) return "off";  // OFF, COFF, NOFF, STOFF, ...
  static constexpr std::array<std::string_view, 12> kObjWords = {"v", "vt", "vn", "vp", "f", "o", "g", "s", "l", "p", "mtllib", "usemtl"};
  if (std::find(kObjWords.begin(), kObjWords.end(), word) != kObjWords.end()) return "obj";
  return {};
}

std::string count(std::size_t n, std::string_view singular, std::string_view plural) {
  return std::to_string(n) + " " + std::string(n == 1 ? singular : plural);
}

void add_warnings(MeshReport& r) {
  if (r.dropped_triangles > 0) r.warnings.push_back("dropped " + count(r.dropped_triangles, "degenerate triangle", "degenerate triangles"));
  if (r.boundary_edges > 0) r.warnings.push_back("open mesh: " + count(r.boundary_edges, "boundary edge", "boundary edges"));
  if (r.non_manifold_edges > 0) r.warnings.push_back(count(r.non_manifold_edges, "non-manifold edge", "non-manifold edges"));
}

}  // namespace

tl::expected<LoadedMesh, LoadError> load_mesh(std::string_view bytes, const LoadOptions& options) {
  if (bytes.empty()) return tl::unexpected(LoadError{LoadErrorCode::empty_input, "empty mesh input"});
  std::string format = lower(trim(options.format));
  if (format.starts_with('.')) format.erase(0, 1);
  if (format.empty()) {
    format = detect_format(bytes);
  } else if (!is_mesh_format(format)) {
    return tl::unexpected(LoadError{LoadErrorCode::unsupported_format, "unsupported mesh format '" + std::string(options.format) + "'"});
  }
  // Bound memory before assimp parses: a binary STL states its triangle count up front.
  if (const auto n = binary_stl_count(bytes); format == "stl" && n && *n > options.max_triangles) {
    return tl::unexpected(LoadError{LoadErrorCode::too_many_triangles, std::to_string(*n) + " triangles, limit " + std::to_string(options.max_triangles)});
  }

  LoadedMesh out;
  auto raw = detail::import_scene(bytes, format, geom::mm_per_unit(options.units), options.max_triangles, out.report);
  if (!raw) return tl::unexpected(std::move(raw.error()));
  out.mesh = detail::clean_mesh(std::move(*raw), out.report);
  if (out.mesh.triangles.empty()) {
    const std::size_t dropped = out.report.dropped_triangles;
    return tl::unexpected(LoadError{LoadErrorCode::no_triangles, dropped == 0 ? std::string("the input has no triangles")
                                                                                : "all " + count(dropped, "triangle is", "triangles are") + " degenerate"});
  }
  add_warnings(out.report);
  return out;
}

std::string format_from_media_type(std::string_view media_type) {
  const std::string type = lower(trim(media_type.substr(0, media_type.find(';'))));
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 14> kTypes = {{
      {"model/stl", "stl"}, {"application/sla", "stl"}, {"model/x.stl-binary", "stl"},
      {"model/x.stl-ascii", "stl"}, {"application/vnd.ms-pki.stl", "stl"},
      {"model/obj", "obj"},
      {"application/x-ply", "ply"}, {"model/x-ply", "ply"},
      {"model/gltf+json", "gltf"}, {"model/gltf-binary", "glb"},
      {"model/3mf", "3mf"}, {"application/vnd.ms-package.3dmanufacturing-3dmodel+xml", "3mf"},
      {"application/x-off", "off"}, {"model/x-off", "off"},
  }};
  for (const auto& [name, format] : kTypes) {
    if (type == name) return std::string(format);
  }
  return {};
}

bool is_mesh_format(std::string_view format) {
  return std::find(kFormats.begin(), kFormats.end(), format) != kFormats.end();
}

}  // namespace seampath::mesh
