#include "seampath/workpiece/tjoint.hpp"

#include <cmath>

#include "seampath/geometry/primitives.hpp"

namespace seampath::workpiece {

geom::TriangleMesh tjoint_mesh(const TJointOptions& o) {
  const double half_w = 0.5 * o.flange_width, half_t = 0.5 * o.web_thickness, top = o.flange_thickness;
  const geom::TriangleMesh flange = geom::box_mesh({0, -half_w, 0}, {o.length, half_w, top});
  geom::TriangleMesh web = geom::box_mesh({0, -half_t, top}, {o.length, half_t, top + o.web_height});
  if (o.web_tilt_deg != 0) {
    // About the web's +y foot edge (the seam line), so that the seam itself stays in place.
    const geom::Vec3 foot(0, half_t, top);
    const Eigen::Isometry3d T = Eigen::Translation3d(foot) *
                                Eigen::AngleAxisd(-o.web_tilt_deg * M_PI / 180, geom::Vec3::UnitX()) *
                                Eigen::Translation3d(-foot);
    web = geom::transformed(std::move(web), T);
  }
  if (o.web_skew_deg != 0) {
    const geom::Vec3 end(0, half_t, top);
    const Eigen::Isometry3d T = Eigen::Translation3d(end) *
                                Eigen::AngleAxisd(o.web_skew_deg * M_PI / 180, geom::Vec3::UnitZ()) *
                                Eigen::Translation3d(-end);
    web = geom::transformed(std::move(web), T);
  }
  return geom::merged(flange, web);
}

geom::Vec3 tjoint_seam_point(const TJointOptions& o, double x) {
  // The tilt turns the web about this very line; the skew turns the line about its x = 0 end.
  const double skew = o.web_skew_deg * M_PI / 180;
  return {x * std::cos(skew), 0.5 * o.web_thickness + x * std::sin(skew), o.flange_thickness};
}

geom::Vec3 tjoint_seam_bisector() { return geom::Vec3(0, 1, 1).normalized(); }

}  // namespace seampath::workpiece
