#include "stand_in_line/navigation/grid_planner.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "stand_in_line/common/options.h"

namespace stand_in_line::navigation {
namespace {

constexpr double kRes = 0.05;  // [m/cell]

// A w x h map of free cells (origin 0, 0) with a one-cell wall border.
OccupancyMap Room(int w, int h) {
  OccupancyMap map(w, h, kRes, Eigen::Vector3d::Zero(), CellState::kFree);
  for (int i = 0; i < w; ++i) {
    map.Set(i, 0, CellState::kOccupied);
    map.Set(i, h - 1, CellState::kOccupied);
  }
  for (int j = 0; j < h; ++j) {
    map.Set(0, j, CellState::kOccupied);
    map.Set(w - 1, j, CellState::kOccupied);
  }
  return map;
}

// A wall across the room at column `i` with a doorway of `door_cells` free cells centred at row
// `centre` (0 = no doorway).
void WallWithDoor(OccupancyMap* map, int i, int centre, int door_cells) {
  for (int j = 0; j < map->Height(); ++j) {
    const bool in_door =
        door_cells > 0 && j >= centre - door_cells / 2 && j < centre - door_cells / 2 + door_cells;
    if (!in_door) map->Set(i, j, CellState::kOccupied);
  }
}

// Smallest clearance [m] (up to 1 m) of the robot's centre to an occupied cell's edge along the
// path (sampled every 1 cm), measured by brute force over the cells around each sample.
double MinClearance(const OccupancyMap& map, const std::vector<Eigen::Vector2d>& path) {
  double best = 1.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector2d d = path[k + 1] - path[k];
    const int n = std::max(1, static_cast<int>(d.norm() / 0.01));
    for (int s = 0; s <= n; ++s) {
      const Eigen::Vector2d p = path[k] + d * (static_cast<double>(s) / n);
      const Eigen::Vector2i cell = map.WorldToCell(p);
      const int r = static_cast<int>(1.0 / kRes);
      for (int j = cell.y() - r; j <= cell.y() + r; ++j) {
        for (int i = cell.x() - r; i <= cell.x() + r; ++i) {
          if (map.State(i, j) != CellState::kOccupied) continue;
          const Eigen::Vector2d c = map.CellCenter(i, j);
          // Distance to the cell's square.
          const double dx = std::max(0.0, std::abs(p.x() - c.x()) - 0.5 * kRes);
          const double dy = std::max(0.0, std::abs(p.y() - c.y()) - 0.5 * kRes);
          best = std::min(best, std::hypot(dx, dy));
        }
      }
    }
  }
  return best;
}

TEST(GridPlanner, StraightPathInAnEmptyRoom) {
  const OccupancyMap map = Room(80, 40);  // 4 m x 2 m
  GridPlanner planner(map, GridPlannerOptions{});
  const Eigen::Vector2d start(0.6, 1.0), goal(3.4, 1.0);
  const Plan plan = planner.MakePlan(start, goal);
  ASSERT_TRUE(plan.Ok()) << plan.message;
  EXPECT_FALSE(plan.start_moved);
  EXPECT_FALSE(plan.goal_moved);
  EXPECT_TRUE(plan.path.front().isApprox(start));
  EXPECT_TRUE(plan.path.back().isApprox(goal));
  // Simplified: the straight line, not a staircase of cells.
  EXPECT_LE(plan.path.size(), 3u);
  EXPECT_NEAR(plan.length_m, 2.8, 0.06);
}

TEST(GridPlanner, PathAroundAWallKeepsTheInflation) {
  // 6 m x 4 m; a wall at x = 3 m from the floor up to y = 3 m: the path must go over its end.
  OccupancyMap map = Room(120, 80);
  for (int j = 0; j < 60; ++j) map.Set(60, j, CellState::kOccupied);
  GridPlannerOptions options;
  GridPlanner planner(map, options);
  const Plan plan = planner.MakePlan({1.0, 1.0}, {5.0, 1.0});
  ASSERT_TRUE(plan.Ok()) << plan.message;
  // Longer than the straight line: up, over the wall's end (y >= 3 + inflation), down: at least
  // twice hypot(2, 2.4) = 6.25 m.
  EXPECT_GT(plan.length_m, 6.2);
  double max_y = 0;
  for (const auto& p : plan.path) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 3.0 + options.robot_radius_m);
  // Nowhere closer to a wall than the robot's radius plus the margin (less a cell of
  // discretization).
  EXPECT_GE(MinClearance(map, plan.path),
            options.robot_radius_m + options.inflation_margin_m - kRes);
  EXPECT_TRUE(planner.PathClear(plan.path));
}

TEST(GridPlanner, NoPathThroughAClosedWall) {
  OccupancyMap map = Room(120, 80);
  WallWithDoor(&map, 60, 0, 0);
  GridPlanner planner(map, GridPlannerOptions{});
  const Plan plan = planner.MakePlan({1.0, 2.0}, {5.0, 2.0});
  EXPECT_EQ(plan.status, PlanStatus::kNoPath);
  EXPECT_TRUE(plan.path.empty());
  EXPECT_NE(plan.message.find("no path"), std::string::npos) << plan.message;
  EXPECT_GT(plan.expanded, 100);  // it did search the left half
}

TEST(GridPlanner, InflatedDoorwayTooNarrowVersusWideEnough) {
  // The robot (radius 0.305 + margin 0.1) needs a doorway wider than 2 * 0.405 = 0.81 m.
  for (const auto& [door_cells, passable] :
       {std::pair{14, false}, std::pair{16, false}, std::pair{20, true}, std::pair{28, true}}) {
    OccupancyMap map = Room(120, 80);
    WallWithDoor(&map, 60, 40, door_cells);
    GridPlanner planner(map, GridPlannerOptions{});
    const Plan plan = planner.MakePlan({1.0, 1.0}, {5.0, 3.0});
    EXPECT_EQ(plan.Ok(), passable) << "doorway of " << door_cells * kRes << " m: " << plan.message;
    if (plan.Ok()) {
      EXPECT_GE(MinClearance(map, plan.path), 0.405 - kRes) << door_cells;
    }
  }
  // With a smaller margin the 0.8 m doorway opens (0.305 + 0.05 < 0.4).
  OccupancyMap map = Room(120, 80);
  WallWithDoor(&map, 60, 40, 16);
  GridPlannerOptions thin;
  thin.inflation_margin_m = 0.03;
  GridPlanner planner(map, thin);
  EXPECT_TRUE(planner.MakePlan({1.0, 1.0}, {5.0, 3.0}).Ok());
}

TEST(GridPlanner, UnknownCellsBlockOnlyWhenConfigured) {
  // A band of unknown cells across the room.
  OccupancyMap map = Room(120, 80);
  for (int j = 1; j < 79; ++j) {
    for (int i = 55; i < 65; ++i) map.Set(i, j, CellState::kUnknown);
  }
  GridPlanner blocked(map, GridPlannerOptions{});
  EXPECT_EQ(blocked.MakePlan({1.0, 2.0}, {5.0, 2.0}).status, PlanStatus::kNoPath);
  GridPlannerOptions open;
  open.unknown_is_obstacle = false;
  GridPlanner through(map, open);
  EXPECT_TRUE(through.MakePlan({1.0, 2.0}, {5.0, 2.0}).Ok());
}

TEST(GridPlanner, EndpointInsideTheInflationMovesToTheNearestFreeCell) {
  const OccupancyMap map = Room(120, 80);
  GridPlanner planner(map, GridPlannerOptions{});
  // 0.3 m from the bottom wall: inside the 0.405 m inflation, 0.15 m from its edge.
  const Eigen::Vector2d start(1.0, 0.3), goal(5.0, 0.3);
  const Plan plan = planner.MakePlan(start, goal);
  ASSERT_TRUE(plan.Ok()) << plan.message;
  EXPECT_TRUE(plan.start_moved);
  EXPECT_TRUE(plan.goal_moved);
  EXPECT_TRUE(plan.path.front().isApprox(start));  // the robot's own position comes first
  ASSERT_GE(plan.path.size(), 3u);
  EXPECT_NEAR(plan.path[1].x(), 1.0, 0.05);
  EXPECT_NEAR(plan.path[1].y(), 0.05 + 0.405, 0.06);
  EXPECT_NEAR(plan.path.back().y(), 0.05 + 0.405, 0.06);
  EXPECT_TRUE(planner.Traversable(plan.path.back()));

  // Deep inside a wall block, farther than the search radius from any free cell: a failure.
  OccupancyMap solid = Room(120, 80);
  for (int j = 1; j < 40; ++j) {
    for (int i = 1; i < 50; ++i) solid.Set(i, j, CellState::kOccupied);
  }
  GridPlanner p2(solid, GridPlannerOptions{});
  const Plan bad_start = p2.MakePlan({1.0, 0.5}, {5.0, 3.0});
  EXPECT_EQ(bad_start.status, PlanStatus::kStartBlocked) << bad_start.message;
  const Plan bad_goal = p2.MakePlan({5.0, 3.0}, {1.0, 0.5});
  EXPECT_EQ(bad_goal.status, PlanStatus::kGoalBlocked) << bad_goal.message;
  const Plan outside = p2.MakePlan({5.0, 3.0}, {50.0, 3.0});
  EXPECT_EQ(outside.status, PlanStatus::kGoalBlocked);
  EXPECT_NE(outside.message.find("outside the map"), std::string::npos) << outside.message;
}

TEST(GridPlanner, TemporaryObstaclesForceADetourAndClear) {
  // A 6 m x 4 m room, a wall with two doorways (1.2 m each, at y = 1 and y = 3).
  OccupancyMap map = Room(120, 80);
  for (int j = 0; j < 80; ++j) {
    const bool door = (j >= 8 && j < 32) || (j >= 48 && j < 72);
    if (!door) map.Set(60, j, CellState::kOccupied);
  }
  GridPlanner planner(map, GridPlannerOptions{});
  const Plan direct = planner.MakePlan({1.0, 1.0}, {5.0, 1.0});
  ASSERT_TRUE(direct.Ok());
  EXPECT_NEAR(direct.length_m, 4.0, 0.1);  // through the lower doorway

  // A person standing in the lower doorway, seen as a few returns.
  planner.AddObstacles({{2.95, 1.0}, {2.95, 0.9}, {2.95, 1.1}});
  EXPECT_GT(planner.ObstacleCells(), 0);
  EXPECT_FALSE(planner.PathClear(direct.path));
  EXPECT_FALSE(planner.Traversable({3.0, 1.0}));
  const Plan detour = planner.MakePlan({1.0, 1.0}, {5.0, 1.0});
  ASSERT_TRUE(detour.Ok()) << detour.message;
  double max_y = 0;
  for (const auto& p : detour.path) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 2.5);                                 // through the upper doorway
  EXPECT_GT(detour.length_m, 2 * std::hypot(2.0, 1.6));  // via (3, >= 2.6)

  planner.ClearObstacles();
  EXPECT_EQ(planner.ObstacleCells(), 0);
  EXPECT_TRUE(planner.PathClear(direct.path));
  EXPECT_NEAR(planner.MakePlan({1.0, 1.0}, {5.0, 1.0}).length_m, direct.length_m, 1e-9);
}

TEST(GridPlanner, KeepsToTheMiddleOfACorridor) {
  // A 1.8 m corridor (the foyer's) 6 m long: the soft cost keeps the path near the centre line.
  OccupancyMap map = Room(120, 38);  // inner free rows 1..36 = 1.8 m
  GridPlanner planner(map, GridPlannerOptions{});
  const Plan plan = planner.MakePlan({0.6, 0.6}, {5.4, 1.3});
  ASSERT_TRUE(plan.Ok());
  // Midway the path is within 0.2 m of the centre line (y = 0.95).
  for (const auto& p : plan.path) {
    if (p.x() > 1.5 && p.x() < 4.5) {
      EXPECT_NEAR(p.y(), 0.95, 0.2) << p.transpose();
    }
  }
}

TEST(GridPlanner, FoyerOfficeToKiosk) {
  const OccupancyMap map =
      OccupancyMap::Load(std::string(SIL_SOURCE_DIR) + "/data/maps/foyer.yaml");
  GridPlanner planner(map, GridPlannerOptions{});
  const Plan plan = planner.MakePlan({4.0, 16.5}, {34.9, 4.5});
  ASSERT_TRUE(plan.Ok()) << plan.message;
  // data/maps/README.md: the route is about 40 m long.
  EXPECT_GT(plan.length_m, 35.0);
  EXPECT_LT(plan.length_m, 50.0);
  EXPECT_GE(MinClearance(map, plan.path), 0.405 - kRes);
}

TEST(GridPlannerOptions, UnknownKeyAndBadValueAreErrors) {
  auto unknown = OptionReader::FromString("robot_radius: 0.3\n", "planner");
  EXPECT_THROW(GridPlannerOptions::Load(unknown), OptionError);
  auto bad = OptionReader::FromString("inflation_margin_m: -0.1\n", "planner");
  try {
    GridPlannerOptions::Load(bad);
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("inflation_margin_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stand_in_line::navigation
