#pragma once

// Every node's health on /diagnostics (diagnostic_msgs/DiagnosticArray) through
// diagnostic_updater, as rqt_robot_monitor and rosdiagnostic show it: one Updater per node with
// the node's hardware id, updated on a timer of ROS time (sim time under use_sim_time) every
// ~diagnostic_period seconds (diagnostic_updater's own private parameter, default 1; NodeParams
// accepts it on every node). Each status is named "<node>: <task>" by diagnostic_updater.
//
// The tasks (topic names as the nodes subscribe them):
//   stereo_vision  "camera": image pairs (or depth / disparity images) received per second over
//                  the last 5 updates: ERROR with none (a silent camera), WARN below ~min_rate_hz;
//                  OK and "off" while stereo/enable is false (the behaviour does not look), with
//                  the frames dropped as bad and the last reason
//   base_control   "guard": ERROR while the range readings are stale (the base is held), WARN
//                  while the bumper or an obstacle stops a translation, OK otherwise; the
//                  nearest return and the readings' age
//   navigation     "localization": ERROR without odometry for 2 s, WARN when the estimate's
//                  position standard deviation exceeds 0.5 m, OK otherwise; the estimate, its
//                  standard deviations, dead reckoning (hold) and whether a goal runs
//   sim            "simulation": the achieved real-time factor (sim seconds per wall second over
//                  the last update) against ~realtime_factor: WARN below 80 % of it
//   pan_tilt       "head": the joints' positions and targets
//   text_to_speech "speech": utterances spoken and failed, WARN after a failure until the next
//                  success
//   stand_in_line, coffee_task  "errand": OK idle or the errand's state, WARN while it waits
//                  without a robot pose or for the move_base server

#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

namespace stand_in_line_ros {

class NodeDiagnostics {
 public:
  NodeDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
                  const std::string& hardware_id)
      : updater_(nh, private_nh) {
    updater_.setHardwareID(hardware_id);
    ros::NodeHandle handle(nh);
    timer_ = handle.createTimer(ros::Duration(0.25),
                                [this](const ros::TimerEvent& /*event*/) { updater_.update(); });
  }
  NodeDiagnostics(const NodeDiagnostics&) = delete;
  NodeDiagnostics& operator=(const NodeDiagnostics&) = delete;

  // Adds a task: `run(status)` fills status's summary and values at each update.
  template <typename Run>
  void Add(const std::string& task, Run run) {
    updater_.add(task, run);
  }
  // For a node without a spinning timer (the sim's own loop): updates when the period is due.
  void Update() { updater_.update(); }

 private:
  diagnostic_updater::Updater updater_;
  ros::Timer timer_;
};

}  // namespace stand_in_line_ros
