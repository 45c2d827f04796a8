#pragma once

// Walls from a map: the occupied cells of an OccupancyMap become static World boxes. Each row's
// horizontal runs of occupied cells become one box each; with merge_rows, identical runs in
// consecutive rows are merged further into one rectangle (a vertical wall is one box, not one per
// row). Boxes stand on the floor and are turned by the map origin's yaw.

#include <vector>

#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/sim/world.h"

namespace stand_in_line::sim {

struct MapBoxOptions {
  double height_m = 2.5;   // box height [m], > 0
  bool merge_rows = true;  // merge identical runs of consecutive rows
};

// Throws std::invalid_argument for height_m <= 0.
std::vector<BoxSpec> MapBoxes(const navigation::OccupancyMap& map,
                              const MapBoxOptions& options = {});

// Adds MapBoxes(map, options) to the world; returns the number of boxes added.
int AddMapBoxes(const navigation::OccupancyMap& map, World* world,
                const MapBoxOptions& options = {});

}  // namespace stand_in_line::sim
