#pragma once

// base_control: the last guard between every velocity request and the wheels (the Base Control
// module of the paper's Figure 12; stand_in_line::navigation::BaseControl): speed limits, stop on
// bump, guarded motion from the laser strip and the sonar ring, stop on stale sensors.
//
// Subscribes:
//   cmd_vel        geometry_msgs/Twist   requests from any module (linear.x [m/s], angular.z
//                  [rad/s], base_link); a non-finite one is logged and ignored; none newer than
//                  ~cmd_timeout_s means stop
//   scan, sonar/<i>, bump                the range sensors (range_input.h; mounts from tf)
//   map            nav_msgs/OccupancyGrid  (latched, from navigation) with tf ~map_frame ->
//                  ~base_frame: returns within map_explained_m of the map's walls and furniture
//                  keep map_clearance_m, not clearance_m (a 0.9 m door passes; people keep the
//                  wider one). Without a map or that transform every return keeps clearance_m.
// Publishes (at ~rate_hz):
//   base/cmd_vel   geometry_msgs/Twist   the guarded command: clipped to the limits, slowed or
//                  stopped before obstacles (only linear.x and angular.z are set)
//   base/blocked   std_msgs/Bool         a requested translation was stopped (an obstacle, the
//                  bump hold or stale readings)
//   /diagnostics   "<node>: guard" (ros/diagnostics.h): ERROR while the readings are stale
// Parameters (private; an unknown one is an error):
//   ~base_control (and config/navigation.yaml's other sections, unused here)  the options:
//                  <rosparam command="load" file="config/navigation.yaml"/>, read key by key;
//   ~config        or that YAML's path instead; neither: built-in defaults
//   dynamic_reconfigure (cfg/BaseControl.cfg): the speed limits, the clearance, the stop margin
//                  and the slow-down distance, live
//   ~rate_hz       [Hz] in [1, 1000] (default 10: the control cycle BaseControl's reaction
//                  time assumes)
//   ~cmd_timeout_s [s] in [0.01, 5] (default 0.5)
//   ~sonars        transducers in the ring, in [0, 64] (default 24)
//   ~min_scan_rate_hz   [Hz] in [0.01, 1000]: the laser's "laser" status warns below (default 5)
//   ~min_sonar_rate_hz  [Hz] per transducer in [0.01, 1000]: the "sonar" status warns below
//                  ~sonars times this (default 1; no status with ~sonars 0)
// A parameter out of its range is refused (one FATAL line naming it, exit 1).
//   ~base_frame    (default "base_link")
//   ~map_frame     the map's frame (default "map")

#include <string>

#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "stand_in_line/BaseControlConfig.h"
#include "stand_in_line/navigation/base_control.h"
#include "stand_in_line/navigation/grid_planner.h"
#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/ros/range_input.h"
#include "stand_in_line/ros/reconfigure.h"

namespace stand_in_line_ros {

class BaseControlNode {
 public:
  BaseControlNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void OnCmdVel(const geometry_msgs::Twist& twist);
  void OnMap(const nav_msgs::OccupancyGrid& grid);
  void OnTimer(const ros::TimerEvent& event);

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<TopicRate> scan_rate_, sonar_rate_;  // before ranges_, which ticks them
  std::unique_ptr<stand_in_line::navigation::BaseControl> control_;
  std::unique_ptr<Reconfigure<stand_in_line::BaseControlConfig>> reconfigure_;
  std::unique_ptr<RangeInput> ranges_;
  double cmd_timeout_s_ = 0.5;
  stand_in_line::Velocity command_;
  ros::Time command_time_;
  bool have_command_ = false;
  ros::Publisher cmd_pub_, blocked_pub_;
  std::string stop_reason_;  // why the last cycle refused a translation (empty: it did not)
  stand_in_line::navigation::BaseControlOutput last_;  // the last cycle's output
  double readings_timeout_s_ = 0.5;
  void GuardStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  std::unique_ptr<NodeDiagnostics> health_;
  ros::Subscriber cmd_sub_, map_sub_;
  std::string base_frame_, map_frame_;
  std::unique_ptr<stand_in_line::navigation::GridPlanner> map_;  // the walls' distance field
  bool map_pose_ok_ = true;  // the last cycle found map -> base_frame (for logging changes)
  ros::Timer timer_;
};

}  // namespace stand_in_line_ros
