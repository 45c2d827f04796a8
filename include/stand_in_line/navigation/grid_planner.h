#pragma once

// Global path planning on the occupancy grid (the navigation module's path planner, paper §4):
// A* over the map's cells, 8-connected, on the configuration space of a round robot, i.e. the grid
// inflated by the robot's radius plus a margin. The inflation comes from one distance transform
// (cv::distanceTransform) of the blocked cells: a cell is traversable when the robot's centre can
// stand on it with at least radius + margin to every blocked cell. The same transform gives a soft
// cost that keeps paths away from walls where there is room (the middle of a corridor rather than
// its inflated edge).
//
// Blocked cells: occupied cells, unknown cells (optionally), cells outside the map, and temporary
// obstacles (points seen by the sonar or the laser: people, a cart) added for re-planning and
// cleared by the caller.
//
// Frames: world points in the map frame [m]. No clock, no ROS.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stand_in_line/common/options.h"
#include "stand_in_line/navigation/occupancy_map.h"

namespace stand_in_line::navigation {

struct GridPlannerOptions {
  // [m] the paper's 24-inch base (§4): 0.61 m across. The URDF (urdf/xavier.urdf) says the same.
  double robot_radius_m = 0.305;
  // [m] chosen: 10 cm between the planned centre line's worst point and a wall, enough for a
  // localization error of a few centimetres and the path follower's tracking error. The foyer's
  // narrowest opening (the 1.4 m doorway) leaves 0.59 m of traversable width.
  double inflation_margin_m = 0.10;
  bool unknown_is_obstacle = true;  // unknown cells (outside the building) are walls
  // Soft cost: a step onto a cell whose clearance is within clearance_band_m beyond the inflation
  // costs up to (1 + clearance_weight) times its length, decaying linearly over the band. Chosen:
  // in the foyer's 1.8 m corridor the centre line, 0.9 m from the walls, lies beyond the band
  // (0.405 + 0.3 m) and costs nothing extra, while a path along the inflated edge costs 3x.
  double clearance_band_m = 0.3;
  double clearance_weight = 2.0;
  // [m] a start or goal on a blocked cell moves to the nearest traversable cell within this
  // (a robot localized 5 cm into the inflation, a goal next to a person); farther = failure.
  double endpoint_search_radius_m = 0.5;
  // Shortcut the cell path by straight segments that keep the cell path's own clearance: it loses
  // the staircase of 8-connected steps without cutting closer to a wall than the A* path did.
  bool simplify = true;
  // [m] a temporary obstacle point blocks the cells within this radius (then inflated like a wall).
  // Chosen: a sonar or laser return is the near side of a leg or a body; 0.1 m stands for the rest.
  double obstacle_mark_radius_m = 0.1;

  static GridPlannerOptions Load(OptionReader& reader);
  void Validate() const;
};

enum class PlanStatus { kOk, kStartBlocked, kGoalBlocked, kNoPath };
const char* ToString(PlanStatus status);

struct Plan {
  PlanStatus status = PlanStatus::kNoPath;
  // Map frame [m], from the start to the goal (empty unless kOk). The first point is the start as
  // given; when the start was moved out of the inflation the second point is where it moved to.
  // The last point is the goal, or where it moved to (goal_moved).
  std::vector<Eigen::Vector2d> path;
  bool start_moved = false;
  bool goal_moved = false;
  double length_m = 0;  // of `path`
  int expanded = 0;     // cells taken off the A* queue
  std::string message;  // why it failed, in words, naming the points
  bool Ok() const { return status == PlanStatus::kOk; }
};

class GridPlanner {
 public:
  // Copies what it needs from the map. Throws OptionError for invalid options.
  GridPlanner(const OccupancyMap& map, GridPlannerOptions options);

  // A path between two map-frame points [m]. Never throws for unreachable points: the status says.
  Plan MakePlan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal);

  // Temporary obstacles (map frame [m]); points outside the map are ignored. They stay until
  // ClearObstacles().
  void AddObstacles(const std::vector<Eigen::Vector2d>& points);
  void ClearObstacles();
  int ObstacleCells() const { return obstacle_cells_; }

  // Whether the robot's centre may stand at a point (map frame): in the map and clear of every
  // blocked cell by radius + margin.
  bool Traversable(const Eigen::Vector2d& world);
  // [m] from a point to the nearest blocked cell (its edge); 0 on or outside blocked cells.
  double Clearance(const Eigen::Vector2d& world);
  // [m] from a point to the nearest cell the map itself blocks (walls, furniture, unknown; no
  // temporary obstacle): how well the map explains a range reading there.
  double MapClearance(const Eigen::Vector2d& world) const;
  // Whether the polyline stays traversable (sampled every half cell), e.g. after new obstacles.
  bool PathClear(const std::vector<Eigen::Vector2d>& path, std::size_t from_segment = 0);

  const GridPlannerOptions& Options() const { return options_; }
  double Resolution() const { return resolution_; }

 private:
  void Refresh();  // recomputes clearance and costs after obstacles changed
  bool CellOf(const Eigen::Vector2d& world, int* i, int* j) const;
  Eigen::Vector2d Center(int i, int j) const;
  bool Free(int i, int j) const { return cost_.at<float>(j, i) >= 0; }
  double CellClearance(int i, int j) const;  // [m]
  bool NearestFree(int i, int j, int* fi, int* fj) const;
  bool SegmentKeeps(int i0, int j0, int i1, int j1, double min_clearance) const;

  GridPlannerOptions options_;
  int width_ = 0, height_ = 0;
  double resolution_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  cv::Mat static_blocked_;  // CV_8U 1 = blocked by the map, row j, column i
  cv::Mat obstacles_;       // CV_8U 1 = blocked by a temporary obstacle
  int obstacle_cells_ = 0;
  cv::Mat static_distance_;  // CV_32F [cells] to the nearest cell the map blocks
  cv::Mat distance_;         // CV_32F [cells] from a cell centre to the nearest blocked cell centre
  cv::Mat cost_;             // CV_32F step-cost factor >= 1, or -1 when not traversable
  bool dirty_ = true;
};

}  // namespace stand_in_line::navigation
