#pragma once

// pan_tilt: the head's joints (the Pan/Tilt module of the paper's Figure 12), within the URDF's
// limits and at a bounded speed.
//
// Subscribes:
//   pan_tilt/command  sensor_msgs/JointState  targets by name in `position` (only the joints
//                     named; a target outside the limits is clamped with a warning)
// Publishes:
//   joint_states      sensor_msgs/JointState  the pan and tilt joints' positions [rad] and
//                     velocities [rad/s], at ~config's rate_hz (for robot_state_publisher);
//                     one message per stamp (under use_sim_time, at most one per /clock step)
// Parameters (private unless said; an unknown private one is an error):
//   robot_description  (global, found by searchParam) the URDF; the joints' <limit> lower, upper
//                      and velocity bound the motion
//   ~max_speed_rad_s, ~rate_hz  the options (config/pan_tilt.yaml's keys, loaded with <rosparam
//                      command="load">); or ~config, that YAML's path; neither: built-in defaults
//   ~pan_joint, ~tilt_joint  the URDF's joint names (default "pan_joint", "tilt_joint")

#include <memory>
#include <string>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/ros/diagnostics.h"

namespace stand_in_line_ros {

// A revolute joint's limits from URDF text; throws std::runtime_error naming the joint when it
// is missing, not revolute, or has no <limit>.
stand_in_line::control::JointRange JointRangeFromUrdf(const std::string& urdf_xml,
                                                      const std::string& joint);

class PanTiltNode {
 public:
  PanTiltNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void OnCommand(const sensor_msgs::JointState& command);
  void OnTimer(const ros::TimerEvent& event);

  std::string pan_joint_;
  std::string tilt_joint_;
  stand_in_line::control::PanTiltOptions options_;
  std::unique_ptr<stand_in_line::control::PanTiltController> controller_;
  ros::Time last_step_;   // the stamp of the last joint_states
  bool stepped_ = false;  // last_step_ is set
  ros::Publisher joints_pub_;
  ros::Subscriber command_sub_;
  ros::Timer timer_;
  int clamped_ = 0;  // targets clamped to the limits
  std::unique_ptr<NodeDiagnostics> health_;
};

}  // namespace stand_in_line_ros
