#pragma once

// coffee_task: the coffee errand of the paper's Table 2 (behavior::CoffeeTask) as an actionlib
// server; its navigation legs go to move_base, its line step is the stand_in_line node's.
//
// Action server:
//   buy_coffee   stand_in_line/BuyCoffeeAction
//     goal      deliver_to (PoseStamped, any frame tf brings to ~map_frame): where the order was
//               given and the cup goes; order (empty = "coffee"). Non-finite values or an unknown
//               frame: rejected with the reason (one logged line). A new goal preempts.
//     feedback  step (Table 2, 1-8: CoffeeStep in ros/conversions.h), state (e.g.
//               "stand_in_line/in_line"), detail (the state's reason), when they change
//     result    success (the cup came back) and reason
// Action client:
//   move_base    move_base_msgs/MoveBaseAction  the errand's legs (navigate to the counter, back);
//                SUCCEEDED = arrived, ABORTED/REJECTED = navigation failed; while a leg runs this
//                node sends no cmd_vel (navigation drives)
// Topics and tf: ros/behavior_io.h, with cup_holder/image_raw (the cup check, fed to the core
// cup detector at most every perception period while waiting for the cup); line_state's
// robot_place is the place in line while standing in line, 0 while ordering and waiting for the
// cup at the head, -1 otherwise (the simulator's attendant serves the robot at the head);
// navigation/hold_localization and stereo/enable are true while the errand is at the line
// (standing in line, ordering, waiting for the cup, thanking: sim::AtLine).
// Parameters (private; an unknown one is an error):
//   ~scenario      scenario YAML whose service points are the counters (required; the
//                  stand-in-line task as the trials build it: sim::TaskOf)
//   ~package_root, ~rate_hz and BehaviorIo's, as for stand_in_line (stand_in_line_node.h)
//   ~move_base_wait_s  [s] wait for the move_base server at each leg before failing (default 30)

#include <memory>
#include <optional>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/action_server.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "stand_in_line/BuyCoffeeAction.h"
#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/ros/behavior_io.h"
#include "stand_in_line/sim/trial.h"

namespace stand_in_line_ros {

// The step of the paper's Table 2 (1-8) the errand is at: 1 get the order, 2 navigate to the
// counter, 3 recognize the line (choosing, approaching, looking, moving down it), 4 join it
// (taking the head or entering behind the end), 5 move up in line (in line, asking, passing,
// waiting for / going to a server, at the head), 6 place the order, 7 determine the cup is
// received (waiting for it, thanking), 8 navigate back and announce (and done); 0 for kFailed
// (the feedback before it names the step that failed). `line`: the line sub-state while
// standing in line.
int CoffeeStep(stand_in_line::behavior::CoffeeState state,
               std::optional<stand_in_line::behavior::LineState> line);

class CoffeeTaskNode {
 public:
  CoffeeTaskNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Server = actionlib::ActionServer<stand_in_line::BuyCoffeeAction>;
  using MoveBase = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

  void OnGoal(Server::GoalHandle goal);
  void OnCancel(Server::GoalHandle goal);
  void OnTimer(const ros::TimerEvent& event);
  void Finish(bool success, const std::string& reason);
  // The goal is over: drop it and the behaviour, stop the base, leave the line phase.
  void Release();
  // Sends `goal` to move_base when it differs from the leg running; fills arrived / failed.
  void Navigate(const stand_in_line::social::Pose2& goal, bool* arrived, bool* failed);
  void CancelLeg();

  stand_in_line::sim::TrialConfig config_;
  stand_in_line::behavior::StandInLineTask task_;
  size_t service_ = 0;  // the chosen point of service (the behaviour's last output)
  std::optional<stand_in_line::social::LineModel> model_;
  std::unique_ptr<BehaviorIo> io_;
  std::optional<stand_in_line::behavior::CoffeeTask> coffee_;
  std::optional<stand_in_line::behavior::Order> order_;  // not yet handed to the task
  std::optional<Server::GoalHandle> active_;
  std::optional<stand_in_line::social::Pose2> leg_;  // the move_base goal running
  bool leg_failed_ = false;
  double move_base_wait_s_ = 30;
  double next_cup_frame_ = 0;  // [s] ROS time
  std::string last_state_;
  std::unique_ptr<MoveBase> move_base_;
  std::unique_ptr<Server> server_;
  ros::Timer timer_;
};

}  // namespace stand_in_line_ros
