#pragma once

// The navigation module's goal-to-velocity loop (paper §4; the move_base of this package, without
// its inlined state machine): plan on the inflated grid, follow the path, and when the way is
// blocked (base control stopped for an obstacle, or a return lies on the path ahead) wait a little
// for a person to step aside, then re-plan around what the sensors see; fail when no path exists
// for too long. Its velocity goes through BaseControl, like every command.
//
//   SetGoal ─► kFollowing ─┬─ reached ─────────────────────► kArrived
//                          └─ blocked ─► kBlocked (wait blocked_wait_s)
//                                ├─ re-plan around the seen obstacles ─► kFollowing
//                                ├─ no new path, but the way cleared ─► kFollowing (same path)
//                                └─ no way on for give_up_s ─► kFailed
//
// The way has cleared when base control no longer stops the base and no return lies on the path
// ahead. That matters when the re-plans fail for what is no longer there: obstacles remembered
// for obstacle_memory_s (a person who has walked on), or returns marked while the robot stood
// blocked for another reason (base control without fresh readings, e.g. while it restarts). A
// block met again before the robot got 0.3 m on, along the same path or a new one, is the same
// block: its give_up_s runs on (a new path into the same block is no way on: two people either
// side of a doorway whom the plan passes and base control does not).
//
// Frames: the goal and the pose in the map frame, readings in base_link. No clock: every Step
// carries the time [s]. No ROS.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/common/options.h"
#include "stand_in_line/common/range_readings.h"
#include "stand_in_line/navigation/base_control.h"
#include "stand_in_line/navigation/grid_planner.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/navigation/particle_filter.h"
#include "stand_in_line/navigation/path_follower.h"

namespace stand_in_line::navigation {

struct NavigatorOptions {
  // [s] blocked this long before re-planning (chosen: a walking person clears a 0.6 m wide path in
  // well under 2 s at 1 m/s; a standing one does not).
  double blocked_wait_s = 2.0;
  // [s] re-plan attempts while no path exists are this far apart, and the goal fails after
  // give_up_s of being blocked without a path, or without getting on along the new ones
  // (chosen: a minute of polite waiting).
  double replan_interval_s = 2.0;
  double give_up_s = 60.0;
  // [m] returns within this of the base_link origin become temporary obstacles when re-planning
  // (farther ones are stale by the time the robot gets there), forgotten after obstacle_memory_s.
  double obstacle_range_m = 2.0;
  double obstacle_memory_s = 15.0;
  // [m] of path ahead of the robot checked for returns: a return within radius + clearance of it
  // blocks the way (chosen: the base control's slow-down region plus the stopping distance).
  double blocked_lookahead_m = 0.8;
  double blocked_clearance_m = 0.05;
  double sonar_max_range_m = 6.4;  // [m] sonar readings at or beyond are "no echo"
  // [m] a return this close to a wall or a piece of furniture of the map is the map's own (a door
  // jamb, a table's edge), neither blocking the way nor marked for re-planning: the map already
  // keeps the path off it, and marking it again narrows a 0.9-1.0 m doorway shut. Chosen: the
  // localization error the robot keeps (~0.1 m) plus a cell or two.
  double map_explained_m = 0.2;
  double sonar_half_cone_rad = 0.2617993877991494;  // [rad] half the sonar's 30 deg cone

  static NavigatorOptions Load(OptionReader& reader);
  void Validate() const;
};

enum class NavState { kIdle, kFollowing, kBlocked, kArrived, kFailed };
const char* ToString(NavState state);

struct NavigatorInput {
  double time = 0;         // [s]
  Pose2 pose;              // map frame: the localization estimate
  RangeReadings readings;  // base_link
  // The previous cycle's base control said it stopped a translation for an obstacle.
  bool base_blocked = false;
};

struct NavigatorOutput {
  Velocity velocity;  // base_link, to be passed through BaseControl
  NavState state = NavState::kIdle;
  bool arrived = false;    // event: this step the goal was reached
  bool failed = false;     // event: this step the goal was given up
  bool replanned = false;  // this step made a new plan
  std::string message;     // for the log: why it failed or re-planned
};

class Navigator {
 public:
  // Throws OptionError for invalid options.
  Navigator(const OccupancyMap& map, GridPlannerOptions planner, PathFollowerOptions follower,
            NavigatorOptions options);

  // Plans from `pose` to `goal` (map frame) now; with `align`, the robot ends facing goal.yaw.
  // Returns the plan; when it failed the navigator is kFailed and the plan's message says why.
  const Plan& SetGoal(const Pose2& goal, bool align, const Pose2& pose, double time);
  void Cancel();

  NavigatorOutput Step(const NavigatorInput& input);

  NavState State() const { return state_; }
  const Plan& CurrentPlan() const { return plan_; }
  int Replans() const { return replans_; }
  GridPlanner& Planner() { return planner_; }
  const GridPlanner& Planner() const { return planner_; }

 private:
  std::vector<Eigen::Vector2d> ReadingsInMap(const NavigatorInput& input, double range) const;
  bool WayBlocked(const NavigatorInput& input) const;
  bool Replan(const NavigatorInput& input, NavigatorOutput* out);

  NavigatorOptions options_;
  GridPlanner planner_;
  PathFollower follower_;
  NavState state_ = NavState::kIdle;
  Pose2 goal_;
  bool align_ = false;
  Plan plan_;
  double blocked_since_ = 0;  // [s] this stop began (blocked_wait_s)
  double block_began_ = 0;    // [s] the block began (give_up_s), kept over resumes without progress
  // Where the robot went on after a block (along the same path or a new one).
  std::optional<Eigen::Vector2d> resumed_at_;
  int replans_found_ = 0;     // new paths found since the block began
  std::string block_reason_;  // what stopped the robot last (for the give-up message)
  double last_replan_ = -1e300;
  int replans_ = 0;
  struct Seen {
    Eigen::Vector2d point;
    double time;
  };
  std::vector<Seen> seen_;  // temporary obstacles (map frame) with the time they were seen
};

// Every navigation options section of config/navigation.yaml.
struct NavigationOptions {
  ParticleFilterOptions particle_filter;
  GridPlannerOptions planner;
  PathFollowerOptions follower;
  BaseControlOptions base_control;
  NavigatorOptions navigator;

  // Sections as the member names, each optional (absent = defaults); unknown keys throw.
  static NavigationOptions Load(OptionReader& reader);
  static NavigationOptions LoadFile(const std::string& path);
  // Every section's Validate(); throws OptionError naming the first bad key.
  void Validate() const;
};

}  // namespace stand_in_line::navigation
