#pragma once
// Private: the scan's offset from each planar face of the CAD sample, for verify's face check.
#include <vector>

#include "seampath/geometry/types.hpp"

namespace seampath::registration::detail {

struct FaceOffset {
  geom::Vec3 normal = geom::Vec3::Zero();  // CAD frame
  geom::Vec3 centre = geom::Vec3::Zero();  // CAD frame: the mean of its samples with an offset
  std::size_t samples = 0;                 // with an offset
  double offset_mm = 0;                    // their median offset (+: the scan lies outside the CAD)
  double spread_mm = 0;                    // 1.4826 × their MAD: the scan's noise on the face
};

// The sample's planar faces (normals within 10°, planes within 1 mm; at most 64 faces, the
// rest of a curved part ignored), each with the median of its points' offsets (offsets: one per
// sample point, NaN where none), those with at least min_samples offsets.
std::vector<FaceOffset> face_offsets(const geom::PointCloud& cad_sample, const std::vector<double>& offsets,
                                     std::size_t min_samples);

}  // namespace seampath::registration::detail
