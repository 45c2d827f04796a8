#pragma once

// What the goal-sending nodes (order_coffee, join_line) share: a main that turns a throw into one
// ROS_FATAL line and exit 1, waiting for the action server, and following the goal to its end
// with its outcome printed as the line "<node>: result: <word>" (roslaunch does not pass a
// required node's exit status on, ros_comm #919: scripts/coffee_run.sh reads that line).

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

namespace stand_in_line_ros {

// ros::init as `name`, then `run` with an asynchronous spinner; its return value is the exit
// status, a throw gives one ROS_FATAL line and 1.
inline int RunGoalSender(int argc, char** argv, const std::string& name,
                         const std::function<int()>& run) {
  ros::init(argc, argv, name);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  int status = 1;
  try {
    status = run();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name.c_str(), e.what());
    status = 1;
  }
  spinner.stop();
  ros::shutdown();
  return status;
}

// Waits up to `wait_s` of wall time for `client`'s server; false (and one ROS_ERROR line naming
// `action`) when none came or ROS shut down.
template <typename Client>
bool WaitForActionServer(Client& client, double wait_s, const std::string& name,
                         const std::string& action) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (!client.waitForServer(ros::Duration(0.5))) {
    if (!ros::ok() || ros::WallTime::now() > deadline) {
      ROS_ERROR("%s: no %s action server after %.0f s", name.c_str(), action.c_str(), wait_s);
      return false;
    }
  }
  return true;
}

// Waits until the goal sent at `start` (ROS time) is done, prints
// "[t s] <ok|not_ok>: <reason> (d s of ROS time)" and "<name>: result: <ok|not_ok>", and returns
// 0 when the action succeeded with result.success, 1 otherwise (also on shutdown).
template <typename Client>
int FollowGoal(Client& client, const ros::Time& start, const std::string& name,
               const std::string& ok, const std::string& not_ok) {
  while (ros::ok() && !client.getState().isDone()) ros::Duration(0.2).sleep();
  if (!ros::ok()) {
    std::printf("%s: shut down before the goal ended\n", name.c_str());
    return 1;
  }
  const auto result = client.getResult();
  const bool success =
      client.getState() == actionlib::SimpleClientGoalState::SUCCEEDED && result && result->success;
  const std::string& word = success ? ok : not_ok;
  std::printf("[%8.1f s] %s: %s (%.1f s of ROS time)\n", ros::Time::now().toSec(), word.c_str(),
              result ? result->reason.c_str() : client.getState().getText().c_str(),
              (ros::Time::now() - start).toSec());
  std::printf("%s: result: %s\n", name.c_str(), word.c_str());
  std::fflush(stdout);
  return success ? 0 : 1;
}

}  // namespace stand_in_line_ros
