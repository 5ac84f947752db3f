#include "seampath/geometry/primitives.hpp"

namespace seampath::geom {

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Faces as quads (corner bits x=1, y=2, z=4), counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  update_face_normals(m);
  return m;
}

TriangleMesh merged(TriangleMesh a, const TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  const bool normals = a.face_normals.size() == a.triangles.size() && b.face_normals.size() == b.triangles.size();
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  if (normals) a.face_normals.insert(a.face_normals.end(), b.face_normals.begin(), b.face_normals.end());
  else a.face_normals.clear();
  return a;
}

}  // namespace seampath::geom
