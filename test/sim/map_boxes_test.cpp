#include "stand_in_line/sim/map_boxes.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace stand_in_line::sim {
namespace {

using navigation::CellState;
using navigation::OccupancyMap;

// 40 x 20 cells of 0.1 m, origin (-1, -2): a wall 3 cells thick in columns 30..32 (x in
// [2.0, 2.3)) from row 2 to row 17 (y in [-1.8, -0.2)), and a single occupied cell at (5, 5).
OccupancyMap WallMap() {
  OccupancyMap map(40, 20, 0.1, {-1.0, -2.0, 0.0});
  for (int j = 2; j <= 17; ++j) {
    for (int i = 30; i <= 32; ++i) map.Set(i, j, CellState::kOccupied);
  }
  map.Set(5, 5, CellState::kOccupied);
  map.Set(6, 5, CellState::kUnknown);  // unknown cells are not walls
  return map;
}

TEST(MapBoxes, RunsPerRowBecomeBoxes) {
  const OccupancyMap map = WallMap();
  MapBoxOptions per_row;
  per_row.merge_rows = false;
  const std::vector<BoxSpec> rows = MapBoxes(map, per_row);
  ASSERT_EQ(rows.size(), 17u);  // 16 wall rows + the single cell
  for (const BoxSpec& b : rows) {
    EXPECT_NEAR(b.size.y(), 0.1, 1e-12);
    EXPECT_NEAR(b.size.z(), 2.5, 1e-12);
    EXPECT_NEAR(b.center.z(), 1.25, 1e-12);
  }
  const BoxSpec& first_wall_row = rows[0].size.x() > 0.2 ? rows[0] : rows[1];
  EXPECT_NEAR(first_wall_row.size.x(), 0.3, 1e-12);
  EXPECT_NEAR(first_wall_row.center.x(), 2.15, 1e-12);
  EXPECT_NEAR(first_wall_row.center.y(), -1.75, 1e-12);

  const std::vector<BoxSpec> merged = MapBoxes(map);
  ASSERT_EQ(merged.size(), 2u);
  for (const BoxSpec& b : merged) {
    if (b.size.x() > 0.2) {
      EXPECT_TRUE(b.center.isApprox(Eigen::Vector3d(2.15, -1.0, 1.25), 1e-12));
      EXPECT_TRUE(b.size.isApprox(Eigen::Vector3d(0.3, 1.6, 2.5), 1e-12));
    } else {
      EXPECT_TRUE(b.center.isApprox(Eigen::Vector3d(-0.45, -1.45, 1.25), 1e-12));
      EXPECT_TRUE(b.size.isApprox(Eigen::Vector3d(0.1, 0.1, 2.5), 1e-12));
    }
  }
  MapBoxOptions bad;
  bad.height_m = 0.0;
  EXPECT_THROW(MapBoxes(map, bad), std::invalid_argument);
}

TEST(MapBoxes, RayHitsTheWallWhereTheMapHasIt) {
  const OccupancyMap map = WallMap();
  for (bool merge : {false, true}) {
    World world;
    MapBoxOptions options;
    options.merge_rows = merge;
    options.height_m = 2.0;
    EXPECT_GT(AddMapBoxes(map, &world, options), 0);
    // Along +x at 0.5 m height through the wall's middle: the wall's face is at x = 2.0.
    const auto hit = world.RayCast({0.0, -1.0, 0.5}, {5.0, -1.0, 0.5});
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->point.x(), 2.0, 1e-4);
    EXPECT_EQ(hit->person, -1);
    // Above the wall the ray passes.
    EXPECT_FALSE(world.RayCast({0.0, -1.0, 2.2}, {5.0, -1.0, 2.2}).has_value());
    // Beside the wall (y >= -0.2 is free) the ray passes too.
    EXPECT_FALSE(world.RayCast({0.0, -0.15, 0.5}, {5.0, -0.15, 0.5}).has_value());
  }
}

TEST(MapBoxes, RotatedOriginTurnsTheBoxes) {
  OccupancyMap map(10, 10, 0.1, {0.0, 0.0, M_PI / 2});
  for (int i = 0; i < 10; ++i) map.Set(i, 5, CellState::kOccupied);  // a wall along map x
  World world;
  ASSERT_EQ(AddMapBoxes(map, &world), 1);
  // Map x is world +y; map row 5 is world x in [-0.6, -0.5].
  const auto hit = world.RayCast({0.0, 0.5, 0.5}, {-2.0, 0.5, 0.5});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point.x(), -0.5, 1e-4);
}

}  // namespace
}  // namespace stand_in_line::sim

namespace stand_in_line::sim {
namespace {

// The shipped foyer becomes a few hundred boxes at most, and the office's walls are where
// data/maps/README.md says: from (4.0, 16.5) the east wall's inner face is at x = 6.0.
TEST(MapBoxes, FoyerWallsStandWhereTheReadmeSays) {
  const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(std::string(SIL_SOURCE_DIR) + "/data/maps/foyer.yaml");
  World world;
  const int n = AddMapBoxes(map, &world);
  EXPECT_GT(n, 10);
  EXPECT_LT(n, 300);
  const auto east = world.RayCast({4.0, 16.5, 0.3}, {10.0, 16.5, 0.3});
  ASSERT_TRUE(east.has_value());
  EXPECT_NEAR(east->point.x(), 6.0, 1e-3);
  // Through the office door and down the corridor's width: the corridor's south wall at y = 12.
  const auto south = world.RayCast({2.75, 16.5, 0.3}, {2.75, 5.0, 0.3});
  ASSERT_TRUE(south.has_value());
  EXPECT_NEAR(south->point.y(), 12.0, 1e-3);
  // The kiosk counter's front face at x = 35.5 seen from the served customer's place.
  const auto counter = world.RayCast({34.9, 4.5, 0.8}, {40.0, 4.5, 0.8});
  ASSERT_TRUE(counter.has_value());
  EXPECT_NEAR(counter->point.x(), 35.5, 1e-3);
}

}  // namespace
}  // namespace stand_in_line::sim
