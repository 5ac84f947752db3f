#pragma once
// Weld joints for the view sweep (issue 15): a T (fillet), a lap, an outside corner and a butt
// with a gap, each with or without a locating block, each with the deformations the method must
// flag (the second plate shifted across the seam, or tilted about it). Millimetres, in the
// part's own frame: the seam runs along +x from x = 0 to x = length; +z is up, away from the
// plate the part lies on.
#include <string>

#include "seampath/geometry/types.hpp"

namespace seampath::workpiece {

enum class JointType {
  tee,             // a web standing on a base plate: fillet in the concave 90° corner
  lap,             // an upper plate lying on half of a lower one: fillet at the upper plate's edge
  outside_corner,  // a horizontal plate on a vertical one, flush: the weld lies on the convex edge
  butt,            // two plates edge to edge with a gap: the weld fills the gap, from above
};
const char* to_string(JointType type);

struct JointOptions {
  JointType type = JointType::tee;
  double length = 300;       // along the seam (x)
  double width = 200;        // of the base plate, across the seam (y)
  double thickness = 10;     // of every plate
  double web_height = 80;    // of the tee's web above the base
  double gap = 1;            // of the butt joint
  bool locating_block = false;  // a 40 × 40 × 30 block on the base, on the seam's open side:
                                // its faces across the seam fix the part's position along it
  // The deformed parts: the second plate (web, upper plate, vertical plate, second butt plate)
  // moved across the seam, or turned about the seam line.
  double shift_mm = 0;
  double tilt_deg = 0;
};

struct Joint {
  geom::TriangleMesh mesh;  // closed boxes, outward normals
  // The seam as the CAD (undeformed) has it: seam_point(x) = seam_origin + x·(1, 0, 0).
  geom::Vec3 seam_origin = geom::Vec3::Zero();
  // Unit direction out of the seam between its faces: where a torch comes from.
  geom::Vec3 approach_out = geom::Vec3::UnitZ();
  // Unit horizontal (z = 0) normal of the seam: the azimuth 0 of a view (the open side).
  geom::Vec3 open_side = geom::Vec3::UnitY();
};

Joint make_joint(const JointOptions& options);

// The point a pick aims at, x mm along the seam: the seam itself, or for the butt joint a point
// on the first plate's top 0.25 mm from its edge (a ray down the gap's middle meets nothing).
geom::Vec3 pick_target(const Joint& joint, const JointOptions& options, double x);

}  // namespace seampath::workpiece
