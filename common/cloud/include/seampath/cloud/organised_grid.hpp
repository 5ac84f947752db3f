#pragma once
// The sensor grid of an organised cloud (a PCD with HEIGHT > 1), kept by the cloud reader so that
// the scanned mesh can be triangulated from it (scan's organised_mesh).
#include <cstdint>
#include <vector>

namespace seampath::cloud {

// Where an organised cloud's kept points lie on its sensor grid (row-major, rows top to bottom
// as the sensor wrote them): cells[row · width + col] = index into the cloud's points, −1 where
// that point was dropped (a NaN hole).
struct OrganisedGrid {
  int width = 0, height = 0;
  std::vector<std::int32_t> cells;
};

}  // namespace seampath::cloud
