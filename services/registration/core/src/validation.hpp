#pragma once
// Private: input checks used by more than one public function.
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/registration/icp.hpp"

namespace seampath::registration::detail {

// empty_input, too_few_points, non_finite (field names the point: "cad_sample.points[12]").
// The points' bounding box, found in the same pass (a 1M-point scan is 24 MB: passes cost).
tl::expected<geom::Aabb, Error> validate_points(const std::vector<geom::Vec3>& pts, std::size_t min_points,
                                                const std::string& field);
// unit_mismatch when the diagonals differ by ≥ limit either way.
tl::expected<void, Error> validate_units(const geom::Aabb& cad, const geom::Aabb& scan, double limit);

}  // namespace seampath::registration::detail
