#include "mesh_import.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <utility>
#include <vector>

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace seampath::mesh::detail {

namespace {

constexpr std::size_t kMaxMessage = 200;

struct Instance {
  const aiMesh* mesh;
  Eigen::Matrix4d T;  // scene root ← mesh, node transforms composed
};

// Services print `listening on HOST:PORT` on stdout, so assimp must never log there. Its
// default is the NullLogger; should anything in the process have created a DefaultLogger
// (whose streams may include stdout), the first load replaces it by the NullLogger again.
void keep_assimp_quiet() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!Assimp::DefaultLogger::isNullLogger()) Assimp::DefaultLogger::kill();
  });
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d T;
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) T(r, c) = m[r][c];
  }
  return T;
}

// Only meshes that nodes reference are part of the model (glTF may carry unused ones).
// Iterative, so that a hostile, deeply nested scene cannot overflow the stack here.
std::vector<Instance> collect_instances(const aiScene& scene) {
  std::vector<Instance> out;
  if (scene.mRootNode == nullptr) {
    for (unsigned i = 0; i < scene.mNumMeshes; ++i) out.push_back({scene.mMeshes[i], Eigen::Matrix4d::Identity()});
    return out;
  }
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack{{scene.mRootNode, to_eigen(scene.mRootNode->mTransformation)}};
  while (!stack.empty()) {
    const auto [node, T] = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] < scene.mNumMeshes) out.push_back({scene.mMeshes[node->mMeshes[i]], T});
    }
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
      stack.emplace_back(node->mChildren[i], T * to_eigen(node->mChildren[i]->mTransformation));
    }
  }
  return out;
}

// assimp names the buffer after its magic file name; callers should see neither it nor
// multi-line text.
std::string short_message(std::string message, const std::string& hint) {
  const std::string magic = std::string(AI_MEMORYIO_MAGIC_FILENAME) + "." + hint;
  for (auto pos = message.find(magic); pos != std::string::npos; pos = message.find(magic)) {
    message.replace(pos, magic.size(), "<input>");
  }
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (message.size() > kMaxMessage) message = message.substr(0, kMaxMessage - 3) + "...";
  return message.empty() ? "assimp could not read the input" : message;
}

LoadError error(LoadErrorCode code, std::string message) { return {code, std::move(message)}; }

}  // namespace

tl::expected<geom::TriangleMesh, LoadError> import_scene(std::string_view bytes, const std::string& hint,
                                                         double scale, std::size_t max_triangles,
                                                         MeshReport& report) {
  keep_assimp_quiet();
  Assimp::Importer importer;
  // Triangulate only: welding is ours (across meshes, by exact position), and no step that
  // reorders, merges or "fixes" geometry may hide what the report should say.
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), aiProcess_Triangulate, hint.c_str());
  if (scene == nullptr) return tl::unexpected(error(LoadErrorCode::parse_error, short_message(importer.GetErrorString(), hint)));

  const std::vector<Instance> instances = collect_instances(*scene);
  std::size_t vertices = 0, triangles = 0, others = 0;
  for (const auto& inst : instances) {
    vertices += inst.mesh->mNumVertices;
    for (unsigned f = 0; f < inst.mesh->mNumFaces; ++f) (inst.mesh->mFaces[f].mNumIndices == 3 ? triangles : others)++;
  }
  report.input_vertices = vertices;
  report.input_triangles = triangles;
  if (triangles > max_triangles) {
    return tl::unexpected(error(LoadErrorCode::too_many_triangles, std::to_string(triangles) + " triangles, limit " + std::to_string(max_triangles)));
  }
  if (vertices > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return tl::unexpected(error(LoadErrorCode::too_many_triangles, std::to_string(vertices) + " vertices"));
  }
  if (others > 0) report.warnings.push_back("ignored " + std::to_string(others) + " point/line primitives");

  geom::TriangleMesh raw;
  raw.vertices.reserve(vertices);
  raw.triangles.reserve(triangles);
  for (const auto& inst : instances) {
    const aiMesh& m = *inst.mesh;
    const int base = static_cast<int>(raw.vertices.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      const geom::Vec3 q = scale * (inst.T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>();
      if (!q.allFinite()) return tl::unexpected(error(LoadErrorCode::non_finite, "non-finite vertex coordinate"));
      raw.vertices.push_back(q);
    }
    // A mirroring transform turns counter-clockwise corners clockwise; swap two to undo it.
    const bool mirrored = inst.T.topLeftCorner<3, 3>().determinant() < 0.0;
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m.mNumVertices) return tl::unexpected(error(LoadErrorCode::parse_error, "face index out of range"));
        t[k] = base + static_cast<int>(face.mIndices[k]);
      }
      if (mirrored) std::swap(t[1], t[2]);
      raw.triangles.push_back(t);
    }
  }
  return raw;
}

}  // namespace seampath::mesh::detail
