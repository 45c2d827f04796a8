#pragma once

// Everything the robot's software loads: one options struct per component, each from its file
// under the package's config/ (the same files for the headless trials and the ROS nodes):
//   config/robot.yaml       robot: the loop (RobotLoopOptions)
//   config/perception.yaml  the people detector (Table 1)
//   config/navigation.yaml  localization, planning, path following, base control
//   config/behavior.yaml    stand_in_line, coffee_task, line_model
//   data/personal_space.yaml
// No simulator option lives here: a real robot has none (sim/trial.h adds the simulator's).

#include <string>

#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/navigation/go_to_goal.h"
#include "stand_in_line/navigation/navigator.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::robot {

// config/robot.yaml: robot (the robot loop, robot_loop.h).
struct RobotLoopOptions {
  // [s] a detection every this long (paper §4: the stereo module processed a frame in 800 ms).
  double perception_period_s = 0.8;
  // [m] a detection farther than this from the camera is dropped (paper §5: ~4 m range).
  double max_detection_range_m = 4.5;
  // Go-to-goal driving of the line behaviour's short goals (navigation/go_to_goal.h): turn in
  // place when the heading error exceeds this [rad], else drive with a proportional turn.
  double turn_in_place_rad = 0.35;
  double heading_gain = 1.5;   // [1/s]
  double distance_gain = 0.8;  // [1/s]
  // Which of the behaviours' short goals are planned (robot/motion.h, ShortGoalRouter): a goal
  // farther than this [m], or one whose straight way the robot's body would not clear on the map
  // (a wall, a table, a doorway's jamb), is driven as a navigation leg, planned round the map and
  // round the people the sensors see; nearer ones with a clear way by the go-to-goal controller.
  // Chosen: 1.5 m is two places down a line (0.75 m apart), so moving up and entering from
  // beside the end stay direct while the approach across a room is planned. Taking the head is
  // always direct (robot/errand.cpp, RoutedState: its goal is where people step).
  // plan_short_goals false drives them all directly (the paper's Xavier).
  bool plan_short_goals = true;
  double direct_goal_max_m = 1.5;
  // [m] a planned short goal is handed to the go-to-goal controller for its last this much (the
  // navigator's arrival tolerance is coarser than the behaviour's) or when the leg arrived.
  double handover_m = 0.3;
  // [m] during the line behaviour's approach localization runs while the robot is farther than
  // this from every point of service, and holds nearer (robot::Errand::HoldsLocalization).
  // Measured on the first 30-55 generated line scenarios: 0 (localize through the whole
  // approach, hold from the first look) succeeded in 30 of 55 where 4.5 m succeeded in 25 and no
  // hold at all in 17 of 30 like 0; dead reckoning drifts 0.6-0.9 m over a planned approach.
  double localize_beyond_m = 0.0;
  // Where the robot believes it is: "mcl" (navigation::ParticleFilter on odometry, laser and
  // sonar against the map) or "odometry" (dead reckoning).
  std::string localization = "mcl";
  // [m], [rad] the filter starts spread this much around the known start pose.
  double initial_spread_m = 0.10;
  double initial_spread_rad = 0.05;
  // [s] sensing lost this long (no robot pose: the localization is gone) ends the errand failed,
  // naming what is missing (robot::Errand::StepUnsensed); the behaviours' own time-outs run
  // meanwhile. Chosen: long enough for a respawned navigation node to come back (~3 s).
  double sensing_timeout_s = 10.0;

  static RobotLoopOptions Load(OptionReader& reader);
  void Validate() const;
};

// The go-to-goal driving of the loop's options.
navigation::GoToGoalOptions GoToGoalOptionsOf(const RobotLoopOptions& loop);

struct RobotConfig {
  RobotLoopOptions loop;
  perception::PerceptionOptions perception;
  navigation::NavigationOptions navigation;
  behavior::StandInLineOptions line;
  behavior::CoffeeTaskOptions coffee;
  social::LineOptions line_model;
  social::PersonalSpace space;

  // From the package root's files (above); throws OptionError naming the file and the key.
  static RobotConfig Load(const std::string& package_root);
  // The same, but with config/robot.yaml's and config/behavior.yaml's sections (robot,
  // stand_in_line, coffee_task, line_model) read from `loop_and_behaviour` instead (a ROS node's
  // parameters; absent sections are defaults); the perception, navigation and personal-space
  // files still come from the package root.
  static RobotConfig Load(const std::string& package_root, OptionReader& loop_and_behaviour);
};

}  // namespace stand_in_line::robot
