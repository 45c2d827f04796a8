#pragma once

// Table 1 step 4: edge-preserving smoothing of the distance map (paper §3.1, Figure 6).

#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/distance_map.h"

namespace stand_in_line::perception {

struct SmoothingOptions {
  // [m] neighbours farther than this from the camera are not used (paper: 4 m). Cells beyond it
  // keep their own depth.
  double max_range_m = 4.0;
  // [m] neighbours across a depth gap larger than this are not used, which keeps the edges of
  // overlapping people (paper: 10 cm).
  double max_gap_m = 0.10;

  static SmoothingOptions Load(OptionReader& reader);
  void Validate() const;
};

class Smoother {
 public:
  explicit Smoother(SmoothingOptions options);

  // One pass over the grid, reading `in` and writing a new map:
  //  - an occupied cell within max_range gets the mean of itself and those of its 8 neighbours
  //    that are within max_range and within max_gap of its depth;
  //  - an empty cell is filled with the mean of the opposite neighbour pairs (left-right,
  //    up-down, both diagonals) whose two cells are occupied, within max_range and within
  //    max_gap of each other; so a single-cell hole inside a surface is filled, while a gap
  //    between two people at different depths stays empty.
  DistanceMap Smooth(const DistanceMap& in) const;
  // The same pass, writing into `map` (no second grid: cheaper in a pipeline).
  void SmoothInPlace(DistanceMap* map) const;

  const SmoothingOptions& options() const { return options_; }

 private:
  SmoothingOptions options_;
};

}  // namespace stand_in_line::perception
