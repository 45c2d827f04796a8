#include "stand_in_line/robot/motion.h"

#include <cmath>

#include "stand_in_line/common/format.h"

namespace stand_in_line::robot {

bool GoalMoved(const std::optional<Pose2>& current, const Pose2& goal) {
  return !current || std::hypot(current->x - goal.x, current->y - goal.y) > kGoalMovedM ||
         std::abs(WrapAngle(current->yaw - goal.yaw)) > kGoalMovedRad;
}

namespace {

navigation::GridPlannerOptions BodyOnly(double robot_radius_m) {
  navigation::GridPlannerOptions o;
  o.robot_radius_m = robot_radius_m;
  o.inflation_margin_m = 0.0;
  return o;
}

}  // namespace

ShortGoalRouter::ShortGoalRouter(const navigation::OccupancyMap& map, double robot_radius_m,
                                 double direct_max_m, double handover_m)
    : planner_(map, BodyOnly(robot_radius_m)),
      direct_max_m_(direct_max_m),
      handover_m_(handover_m) {}

bool ShortGoalRouter::StraightClear(const Pose2& from, const Pose2& to) {
  return planner_.PathClear({{from.x, from.y}, {to.x, to.y}});
}

bool ShortGoalRouter::Planned(const Pose2& pose, const Pose2& goal, bool leg_arrived,
                              bool leg_failed) {
  const double distance = std::hypot(goal.x - pose.x, goal.y - pose.y);
  if (GoalMoved(goal_, goal)) {
    goal_ = goal;
    planned_ = distance > handover_m_ && (distance > direct_max_m_ || !StraightClear(pose, goal));
  } else if (planned_ && (leg_arrived || leg_failed || distance <= handover_m_)) {
    planned_ = false;  // handed over for good: this goal is driven directly from here
  }
  return planned_;
}

Motion::Motion(const navigation::OccupancyMap& map, const navigation::NavigationOptions& navigation,
               navigation::GoToGoalOptions go_to_goal)
    : go_to_goal_(go_to_goal),
      navigator_(map, navigation.planner, navigation.follower, navigation.navigator) {}

MotionOutput Motion::Step(double time, const Pose2& pose, const RangeReadings& readings,
                          bool blocked, const MotionRequest& request) {
  MotionOutput out;
  if (request.velocity) {
    out.velocity = *request.velocity;
  } else if (request.goal && request.leg) {
    const Pose2& goal = *request.goal;
    if (GoalMoved(leg_, goal)) {
      leg_ = goal;
      leg_failed_ = false;
      leg_failure_.clear();
      const navigation::Plan& plan = navigator_.SetGoal(goal, true, pose, time);
      out.log.push_back("navigation: planned " + FormatFixed(plan.length_m, 1) + " m to (" +
                        FormatFixed(goal.x, 2) + ", " + FormatFixed(goal.y, 2) + ")" +
                        (plan.message.empty() ? "" : ": " + plan.message));
    }
    navigation::NavigatorInput in;
    in.time = time;
    in.pose = pose;
    in.readings = readings;
    in.base_blocked = blocked;
    const navigation::NavigatorOutput nav = navigator_.Step(in);
    if (nav.replanned) {
      out.replanned = true;
      out.log.push_back("navigation: re-planned" + (nav.message.empty() ? "" : ": " + nav.message));
    }
    if (nav.failed || navigator_.State() == navigation::NavState::kFailed) {
      if (!leg_failed_) {
        out.log.push_back("navigation: failed: " + nav.message);
        leg_failure_ = nav.message.empty() ? navigator_.CurrentPlan().message : nav.message;
      }
      leg_failed_ = true;
    }
    out.velocity = nav.velocity;
    out.arrived = nav.arrived || navigator_.State() == navigation::NavState::kArrived;
  } else if (request.goal) {
    out.arrived = navigation::GoToGoal(go_to_goal_, pose, *request.goal, &out.velocity);
  }
  if (!request.leg && leg_) {
    navigator_.Cancel();
    leg_.reset();
  }
  return out;
}

}  // namespace stand_in_line::robot
