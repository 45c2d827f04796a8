#pragma once

// stand_in_line: the paper's §3.2 behaviour (behavior::StandInLine) as an actionlib server.
//
// Action server:
//   stand_in_line   stand_in_line/StandInLineAction
//     goal      service (PointStamped, any frame tf can bring to ~map_frame) and line_direction
//               [rad, in the service's frame]; for a line that feeds several servers, servers
//               (their poses in the same frame: the head waits at service and goes to whichever
//               servers_free says is free); a non-finite value or an unknown frame is
//               rejected with the reason in the result (and one logged line)
//     feedback  state (behavior/stand_in_line.h ToString(LineState)), place_in_line (people
//               ahead; -1 = not in line yet), every cycle the state or place changes
//     result    success and reason (done at the head, or the failure: a time-out, no line ...)
//   A new goal preempts the active one; a cancel stops the robot.
// Topics, tf and the shared parameters: ros/behavior_io.h (people, scan, sonar/<i>, bump,
// speech/answer, speech/done in; cmd_vel, pan_tilt/command, speech/say, line_state,
// line_markers, navigation/hold_localization (true while a goal is active: the trials
// dead-reckon through the whole line task), stereo/enable (true while a goal is active)).
// Parameters (private; an unknown one is an error):
//   ~package_root  the package folder (default: found above the working directory); its
//                  config/behavior.yaml, config/sim.yaml (robot: go-to-goal gains, detection
//                  range), data/personal_space.yaml are the trials' own (sim::TrialConfig)
//   ~rate_hz       behaviour cycles per second of ROS time (default 10: the trials' 0.1 s)
//   and BehaviorIo's: ~map_frame, ~base_frame, ~sonar_count, ~pan_joint, ~tilt_joint

#include <memory>
#include <optional>
#include <string>

#include <actionlib/server/action_server.h>
#include <ros/ros.h>

#include "stand_in_line/StandInLineAction.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/ros/behavior_io.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/trial.h"

namespace stand_in_line_ros {

// The goal that joins line `line` of `scenario` (an index into its service points, a line
// people queue in, not a fed server): its point of service and direction, and the servers it
// feeds, in frame `frame` (the scenario's map). Throws std::out_of_range for another index.
stand_in_line::StandInLineGoal LineGoalOf(const stand_in_line::sim::Scenario& scenario, int line,
                                          const std::string& frame = "map");

// The behaviour's configuration as the trials load it, from ~package_root.
stand_in_line::sim::TrialConfig LoadBehaviorConfig(NodeParams* params);
// The IO options of that configuration (go-to-goal gains, detection range).
BehaviorIoOptions IoOptionsOf(const stand_in_line::sim::TrialConfig& config, bool cup_camera);

class StandInLineNode {
 public:
  StandInLineNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Server = actionlib::ActionServer<stand_in_line::StandInLineAction>;

  void OnGoal(Server::GoalHandle goal);
  void OnCancel(Server::GoalHandle goal);
  void OnTimer(const ros::TimerEvent& event);
  void Finish(bool success, const std::string& reason);
  // The goal is over: drop it and the behaviour, stop the base, leave the line phase.
  void Release();

  stand_in_line::sim::TrialConfig config_;
  std::unique_ptr<BehaviorIo> io_;
  std::optional<stand_in_line::social::LineModel> model_;
  std::optional<stand_in_line::behavior::StandInLine> line_;
  stand_in_line::behavior::StandInLineTask task_;
  size_t service_ = 0;  // the chosen point of service (the behaviour's last output)
  std::optional<Server::GoalHandle> active_;
  std::string last_state_;
  int last_place_ = -2;
  std::unique_ptr<Server> server_;
  ros::Timer timer_;
};

}  // namespace stand_in_line_ros
