// load_mesh on the container formats (glTF 2.0, GLB, 3MF), each built in the test from its spec:
// one triangle (0,0,0) (1,0,0) (0,1,0), counter-clockwise about +z.
#include "seampath/mesh/mesh_loading.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace seampath::mesh {
namespace {

using geom::Vec3;

template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);  // little-endian host
}

// glTF binary buffer: uint16 indices 0 1 2, two bytes of padding, then three float VEC3s.
std::string triangle_buffer() {
  std::string b;
  for (std::uint16_t i : {0, 1, 2}) put(b, i);
  put<std::uint16_t>(b, 0);
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(b, f);
  return b;  // 44 bytes
}

std::string base64(const std::string& in) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t n = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<unsigned char>(in[i + 1]) << 8;
    if (i + 2 < in.size()) n |= static_cast<unsigned char>(in[i + 2]);
    for (std::size_t k = 0; k < 4; ++k) out += i + k <= in.size() ? abc[(n >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// nodes: the glTF "nodes" array; node 0 is the scene's root. buffer: the "buffers" entry.
std::string gltf_json(const std::string& nodes, const std::string& buffer) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":)" + nodes +
         R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":1},"indices":0}]}],"buffers":[)" + buffer +
         R"(],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":6,"target":34963},)"
         R"({"buffer":0,"byteOffset":8,"byteLength":36,"target":34962}],"accessors":[)"
         R"({"bufferView":0,"componentType":5123,"count":3,"type":"SCALAR","min":[0],"max":[2]},)"
         R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]})";
}

std::string embedded_buffer() {
  return R"({"byteLength":44,"uri":"data:application/octet-stream;base64,)" + base64(triangle_buffer()) + "\"}";
}

void expect_one_triangle(const tl::expected<mesh::LoadedMesh, mesh::LoadError>& r, const Vec3& lo, const Vec3& hi) {
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->report.vertices, 3u);
  EXPECT_EQ(r->report.triangles, 1u);
  EXPECT_EQ(r->report.boundary_edges, 3u);
  ASSERT_EQ(r->mesh.face_normals.size(), 1u);
  EXPECT_TRUE(r->mesh.face_normals[0].isApprox(Vec3::UnitZ())) << r->mesh.face_normals[0].transpose();
  EXPECT_LT((r->mesh.bbox().min - lo).norm(), 1e-9) << r->mesh.bbox().min.transpose();
  EXPECT_LT((r->mesh.bbox().max - hi).norm(), 1e-9) << r->mesh.bbox().max.transpose();
}

TEST(MeshLoadingFormats, GltfWithEmbeddedBufferAndNodeTranslation) {
  const std::string json = gltf_json(R"([{"mesh":0,"translation":[10,0,0]}])", embedded_buffer());
  expect_one_triangle(mesh::load_mesh(json, {}), {10, 0, 0}, {11, 1, 0});
  expect_one_triangle(mesh::load_mesh(json, {.format = "gltf", .units = geom::Units::m}), {10000, 0, 0}, {11000, 1000, 0});
}

TEST(MeshLoadingFormats, NodeTransformsComposeAndMirrorsKeepTheWinding) {
  // Parent moves by +10 in x, child mirrors x: corners at x = 10, 9, 10. Mirroring flips the
  // corners' turning sense, so the loader swaps two to keep the face pointing the same side.
  const std::string nodes = R"([{"children":[1],"translation":[10,0,0]},{"mesh":0,"scale":[-1,1,1]}])";
  expect_one_triangle(mesh::load_mesh(gltf_json(nodes, embedded_buffer()), {}), {9, 0, 0}, {10, 1, 0});
}

TEST(MeshLoadingFormats, Glb) {
  std::string json = gltf_json(R"([{"mesh":0}])", R"({"byteLength":44})");
  json.resize((json.size() + 3) / 4 * 4, ' ');  // chunks are 4-byte aligned
  const std::string bin = triangle_buffer();   // 44 bytes, already aligned
  std::string glb = "glTF";
  put<std::uint32_t>(glb, 2);
  put<std::uint32_t>(glb, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  put<std::uint32_t>(glb, static_cast<std::uint32_t>(json.size()));
  put<std::uint32_t>(glb, 0x4E4F534A);  // "JSON"
  glb += json;
  put<std::uint32_t>(glb, static_cast<std::uint32_t>(bin.size()));
  put<std::uint32_t>(glb, 0x004E4942);  // "BIN\0"
  glb += bin;
  expect_one_triangle(mesh::load_mesh(glb, {}), {0, 0, 0}, {1, 1, 0});
  expect_one_triangle(mesh::load_mesh(glb, {.format = "glb"}), {0, 0, 0}, {1, 1, 0});
}

std::uint32_t crc32(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : data) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A zip archive with "stored" (uncompressed) entries: local headers, central directory, end record.
std::string zip(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string out, central;
  for (const auto& [name, data] : files) {
    const auto offset = static_cast<std::uint32_t>(out.size());
    const auto size = static_cast<std::uint32_t>(data.size());
    const std::uint32_t crc = crc32(data);
    auto common = [&](std::string& s) {  // version needed .. extra field length
      for (std::uint16_t v : {20, 0, 0, 0, 0}) put(s, v);
      put(s, crc), put(s, size), put(s, size);
      put(s, static_cast<std::uint16_t>(name.size())), put<std::uint16_t>(s, 0);
    };
    put<std::uint32_t>(out, 0x04034b50), common(out), out += name, out += data;
    put<std::uint32_t>(central, 0x02014b50), put<std::uint16_t>(central, 20), common(central);
    for (std::uint16_t v : {0, 0, 0}) put(central, v);  // comment length, disk, internal attributes
    put<std::uint32_t>(central, 0), put(central, offset), central += name;
  }
  const auto cd_offset = static_cast<std::uint32_t>(out.size());
  out += central;
  put<std::uint32_t>(out, 0x06054b50);
  for (std::uint16_t v : {0, 0}) put(out, v);
  for (std::size_t k = 0; k < 2; ++k) put(out, static_cast<std::uint16_t>(files.size()));
  put(out, static_cast<std::uint32_t>(central.size())), put(out, cd_offset), put<std::uint16_t>(out, 0);
  return out;
}

TEST(MeshLoadingFormats, ThreeMf) {
  const std::string types =
      R"(<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">)"
      R"(<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>)"
      R"(<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>)";
  const std::string rels =
      R"(<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">)"
      R"(<Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>)";
  const std::string model =
      R"(<?xml version="1.0" encoding="UTF-8"?><model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">)"
      R"(<resources><object id="1" type="model"><mesh><vertices><vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/>)"
      R"(<vertex x="0" y="1" z="0"/></vertices><triangles><triangle v1="0" v2="1" v3="2"/></triangles></mesh></object>)"
      R"(</resources><build><item objectid="1"/></build></model>)";
  const std::string archive = zip({{"[Content_Types].xml", types}, {"_rels/.rels", rels}, {"3D/3dmodel.model", model}});
  expect_one_triangle(mesh::load_mesh(archive, {}), {0, 0, 0}, {1, 1, 0});
  expect_one_triangle(mesh::load_mesh(archive, {.format = "3mf"}), {0, 0, 0}, {1, 1, 0});
}

}  // namespace
}  // namespace seampath::mesh
