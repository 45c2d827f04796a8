#pragma once

// The motion layer between the behaviour and base control: a behaviour's direct velocity passes
// through; a short goal (a few metres with a clear way: the view pose, places down the line) is
// driven by the go-to-goal controller; a navigation leg (the errand's legs across the building,
// and the behaviours' goals that ShortGoalRouter below decides to plan: far, or behind a wall or
// a table) is planned and followed by the navigator, which re-plans when the way is blocked. A
// leg whose goal moves by more than kGoalMovedM / kGoalMovedRad is planned anew. The headless
// trials step this class; over ROS the navigation node runs its legs (move_base) and the
// behaviour nodes their short goals.
//
// Frames: goals and the pose in the map frame, readings in base_link. No clock, no ROS.

#include <optional>
#include <string>
#include <vector>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/range_readings.h"
#include "stand_in_line/navigation/go_to_goal.h"
#include "stand_in_line/navigation/navigator.h"

namespace stand_in_line::robot {

// [m], [rad] a leg's goal that moved by more than this is a new leg.
inline constexpr double kGoalMovedM = 0.05;
inline constexpr double kGoalMovedRad = 0.05;
// Whether `goal` is a new leg against the one being driven (none: always).
bool GoalMoved(const std::optional<Pose2>& current, const Pose2& goal);

struct MotionRequest {
  std::optional<Pose2> goal;
  std::optional<Velocity> velocity;  // takes precedence over the goal
  bool leg = false;                  // the goal is a navigation leg
};

struct MotionOutput {
  Velocity velocity;     // before base control
  bool arrived = false;  // at the goal this cycle
  bool replanned = false;
  std::vector<std::string> log;  // "navigation: planned 42.0 m to (x, y)", re-planned, failed
};

// Which short goals (the behaviours' goals that are not navigation legs: the view pose, places
// down the line, a place behind the end, a server; the Errand keeps the head's goal direct) are
// planned: a goal farther than `direct_max_m`, or one whose
// straight way from the robot crosses what the map's walls and furniture leave the robot's body
// (its radius, no margin), is driven as a navigation leg — planned, followed and re-planned round
// the people the sensors see — until the robot is within `handover_m` of it or the leg arrived;
// then the go-to-goal controller drives the last bit (the behaviour's tolerance is finer than the
// navigator's). The choice is made once per goal (a goal that moved by kGoalMovedM/Rad is a new
// one). The Errand applies it, so that the trials and the ROS behaviour nodes (which send a leg to
// move_base) plan the same goals.
class ShortGoalRouter {
 public:
  ShortGoalRouter(const navigation::OccupancyMap& map, double robot_radius_m, double direct_max_m,
                  double handover_m);
  // Whether `goal` is driven as a leg this cycle, from `pose` (map frame); `leg_arrived` /
  // `leg_failed`: the leg driven last cycle reached its goal / was given up (then the goal is
  // driven directly).
  bool Planned(const Pose2& pose, const Pose2& goal, bool leg_arrived, bool leg_failed);
  // Whether the straight way from `from` to `to` keeps the robot's body off the map's obstacles.
  bool StraightClear(const Pose2& from, const Pose2& to);

 private:
  navigation::GridPlanner planner_;
  double direct_max_m_;
  double handover_m_;
  std::optional<Pose2> goal_;
  bool planned_ = false;
};

class Motion {
 public:
  // Throws OptionError for invalid options.
  Motion(const navigation::OccupancyMap& map, const navigation::NavigationOptions& navigation,
         navigation::GoToGoalOptions go_to_goal);

  // One cycle: `blocked` is whether base control stopped a translation last cycle.
  MotionOutput Step(double time, const Pose2& pose, const RangeReadings& readings, bool blocked,
                    const MotionRequest& request);

  // The leg being driven gave up (no path for too long), until the next leg begins.
  bool LegFailed() const { return leg_failed_; }
  const std::string& LegFailure() const { return leg_failure_; }  // the navigator's reason
  const std::optional<Pose2>& Leg() const { return leg_; }
  navigation::Navigator& navigator() { return navigator_; }
  const navigation::Navigator& navigator() const { return navigator_; }

 private:
  navigation::GoToGoalOptions go_to_goal_;
  navigation::Navigator navigator_;
  std::optional<Pose2> leg_;
  bool leg_failed_ = false;
  std::string leg_failure_;
};

}  // namespace stand_in_line::robot
