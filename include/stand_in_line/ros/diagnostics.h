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
//                  the frames dropped as bad and the last reason; "people": people messages
//                  published per second, the same levels (ERROR while images come but none:
//                  detection fails on every frame)
//   base_control   "guard": ERROR while the range readings are stale (the base is held), WARN
//                  while the bumper or an obstacle stops a translation, OK otherwise; the
//                  nearest return and the readings' age; "laser" and "sonar": scan and
//                  sonar/<i> messages received per second (TopicRate below) against
//                  ~min_scan_rate_hz and ~sonars x ~min_sonar_rate_hz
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

#include <limits>
#include <memory>
#include <string>
#include <utility>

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

// The rate of a topic's messages (diagnostic_updater's FrequencyStatus over the last 5 updates,
// in ROS time) as one status: ERROR "no <what> for 5 updates: <hint>" with none, WARN below
// `min_hz` less 10 %, OK with the rate otherwise. Tick() on every message received.
class TopicRate {
 public:
  TopicRate(std::string what, double min_hz, std::string hint)
      : what_(std::move(what)),
        hint_(std::move(hint)),
        min_hz_(min_hz),
        rate_(diagnostic_updater::FrequencyStatusParam(&min_hz_, &max_hz_, 0.1, 5), what_) {}
  TopicRate(const TopicRate&) = delete;
  TopicRate& operator=(const TopicRate&) = delete;

  void Tick() { rate_.tick(); }
  void Run(diagnostic_updater::DiagnosticStatusWrapper& status) {
    rate_.run(status);
    using diagnostic_msgs::DiagnosticStatus;
    if (status.level == DiagnosticStatus::ERROR) {
      status.summary(DiagnosticStatus::ERROR, "no " + what_ + " for 5 updates: " + hint_);
    } else if (status.level == DiagnosticStatus::WARN) {
      status.summary(DiagnosticStatus::WARN, what_ + " below " + std::to_string(min_hz_) + " Hz");
    } else {
      status.summary(DiagnosticStatus::OK, what_ + " coming");
    }
  }

 private:
  std::string what_, hint_;
  double min_hz_;
  double max_hz_ = std::numeric_limits<double>::infinity();
  diagnostic_updater::FrequencyStatus rate_;
};

}  // namespace stand_in_line_ros
