#pragma once

// Table 1 step 5: connected-component clustering of the distance map (paper §3.1): cells whose
// points lie within 5 cm of each other are connected; small clusters are dropped.
//
// Written by hand rather than with PCL's EuclideanClusterExtraction because the distance map is
// a grid: every point within the tolerance of a cell lies in a fixed window of grid neighbours
// (tolerance / cell in each direction), so a union-find over that window is linear in the
// number of cells and needs no kd-tree. It gives the same clusters as PCL's on the same points
// (bench/perception_bench.cpp checks this) at a fraction of the cost.

#include <cstdint>
#include <vector>

#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/distance_map.h"

namespace stand_in_line::perception {

struct ClusteringOptions {
  double tolerance_m = 0.05;  // [m] connection distance (paper: 5 cm)
  // Clusters with fewer cells are dropped (paper: "a threshold number of data points"). A person
  // at 4 m covers about 5000 cells of 1 cm; 500 keeps someone half hidden and drops noise.
  int min_points = 500;

  static ClusteringOptions Load(OptionReader& reader);
  void Validate() const;
};

struct Cluster {
  std::vector<int> cells;  // indices r * cols + c into the distance map, ascending
  int min_row = 0, max_row = 0, min_col = 0, max_col = 0;
};

class Clusterer {
 public:
  explicit Clusterer(ClusteringOptions options);

  // Clusters, largest first. Reuses scratch grids between calls: use one Clusterer per thread.
  std::vector<Cluster> Extract(const DistanceMap& map) const;

  const ClusteringOptions& options() const { return options_; }

 private:
  // Grids over the bounding box of the occupied cells (box index b = (r - r0) * bw + c - c0),
  // kept between calls so a frame costs time in its occupied cells, not in the whole grid.
  struct Scratch {
    int r0 = 0, c0 = 0, bw = 0, bh = 0;
    int words = 0;                   // 64-bit words per box row of `occupied`
    std::vector<uint64_t> occupied;  // per box row: bit per cell
    std::vector<int> id;             // per box cell: compact id, -1 = empty
    std::vector<int> label;          // per box cell: pass-1 set, -1 = empty
    std::vector<int> run_end;        // per occupied box cell: last column of its label's run
    std::vector<float> depth;        // per box cell [m], 0 = empty
    std::vector<int> cell_of;        // per id: distance-map index
    std::vector<int> box_of;         // per id: box index
  };
  void Index(const DistanceMap& map, int reach) const;

  ClusteringOptions options_;
  mutable Scratch scratch_;
};

}  // namespace stand_in_line::perception
