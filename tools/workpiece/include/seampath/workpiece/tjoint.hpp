#pragma once
// A T-joint workpiece (issue 7's sample job): a web plate standing on a flange plate, to be
// joined by fillet welds along the two inner corners. Millimetres, in the part's own frame:
// the flange lies on z ∈ [0, flange_thickness], the web stands on it centred on y = 0 and both
// run along x ∈ [0, length]. The seam of the +y side is the line y = web_thickness/2,
// z = flange_thickness.
#include "seampath/geometry/types.hpp"

namespace seampath::workpiece {

struct TJointOptions {
  double length = 200;
  double flange_width = 160;     // along y
  double flange_thickness = 10;
  double web_height = 100;       // above the flange
  double web_thickness = 10;
  // A deformed part: the web leans this far towards +y about its foot on the +y side (a badly
  // tacked plate); 0 for the nominal part.
  double web_tilt_deg = 0;
  // Another deformation: the web turned this far about the vertical line through the x = 0 end of
  // its +y foot (tacked off its mark at the far end): the seam at x moves x·sin(skew) along y.
  double web_skew_deg = 0;
};

// Two closed boxes (the plates), outward face normals.
geom::TriangleMesh tjoint_mesh(const TJointOptions& options = {});

// The point of the +y seam x mm from its x = 0 end (where the deformations put it), and the unit bisector of the corner pointing out of it (between the
// flange top's normal +z and the web face's normal +y): the direction a torch approaches from.
geom::Vec3 tjoint_seam_point(const TJointOptions& options, double x);
geom::Vec3 tjoint_seam_bisector();

}  // namespace seampath::workpiece
