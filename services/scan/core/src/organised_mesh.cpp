#include "seampath/scan/organised_mesh.hpp"

#include <utility>

#include "grid_triangles.hpp"

namespace seampath::scan {

geom::TriangleMesh organised_mesh(const geom::PointCloud& cloud, const cloud::OrganisedGrid& grid,
                                  double max_jump_mm, const geom::Vec3& viewpoint) {
  geom::TriangleMesh mesh;
  mesh.vertices = cloud.points;
  std::vector<double> depth;
  depth.reserve(cloud.points.size());
  for (const geom::Vec3& p : cloud.points) depth.push_back((p - viewpoint).norm());
  mesh.triangles = detail::grid_triangles(grid.height, grid.width, grid.cells, depth, max_jump_mm);

  const bool normals = cloud.has_normals();
  long long agree = 0;  // faces that agree minus faces that disagree with the normals
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const geom::Vec3 &a = cloud.points[std::size_t(t[0])], &b = cloud.points[std::size_t(t[1])],
                     &c = cloud.points[std::size_t(t[2])];
    const geom::Vec3 facing = normals ? geom::Vec3(cloud.normals[std::size_t(t[0])] + cloud.normals[std::size_t(t[1])] +
                                                   cloud.normals[std::size_t(t[2])])
                                      : geom::Vec3(viewpoint - (a + b + c) / 3);
    const double s = (b - a).cross(c - a).dot(facing);
    agree += s > 0 ? 1 : s < 0 ? -1 : 0;
  }
  if (agree < 0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  geom::update_face_normals(mesh);
  return mesh;
}

}  // namespace seampath::scan
