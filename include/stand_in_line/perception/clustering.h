#pragma once

// Table 1 step 5: connected-component clustering of the distance map (paper §3.1): cells whose
// points lie within 5 cm of each other are connected; small clusters are dropped.
//
// Written by hand rather than with PCL's EuclideanClusterExtraction because the distance map is
// a grid: every point within the tolerance of a cell lies in a fixed window of grid neighbours
// (tolerance / cell in each direction), so a union-find over that window is linear in the
// number of cells and needs no kd-tree. It gives the same clusters as PCL's on the same points
// (bench/perception_bench.cpp checks this) at a fraction of the cost.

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

  // Clusters, largest first.
  std::vector<Cluster> Extract(const DistanceMap& map) const;

  const ClusteringOptions& options() const { return options_; }

 private:
  ClusteringOptions options_;
};

}  // namespace stand_in_line::perception
