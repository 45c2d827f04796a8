#pragma once

// sim: the simulated world of a scenario (stand_in_line::sim::Simulation: Bullet walls and
// people, the queueing crowd, the attendant, Xavier's base and sensors) as a ROS node. It owns
// the time: it steps the world on its own thread and publishes /clock (run everything else with
// use_sim_time). It knows nothing of the robot's software: the robot's nodes drive it through
// base/cmd_vel, joint_states and speech/say, as the real base, head and loudspeaker would be.
//
// Publishes (every step of ~step_s sim seconds unless said; stamps are sim time):
//   /clock                    rosgraph_msgs/Clock   the sim time after each step
//   odom                      nav_msgs/Odometry     the base's noisy wheel odometry, frame odom,
//                                                   child base_link (twist in base_link); pose
//                                                   covariance: the error model's, propagated
//                                                   (sim::Base::OdometryCovariance)
//   /tf                       odom -> base_link     the same pose
//   scan                      sensor_msgs/LaserScan the laser strip, frame: the URDF's laser link;
//                                                   a beam without a return reads +inf
//   sonar/<i>                 sensor_msgs/Range     transducer i = 0..N-1 (24 on Xavier), frame
//                                                   sonar_<i>, range from the transducer; no echo
//                                                   reads max_range
//   bump                      std_msgs/Bool         a bump panel is in contact
//   stereo/left/image_rect, stereo/right/image_rect  sensor_msgs/Image mono8, the rectified pair
//   stereo/left/camera_info, stereo/right/camera_info  sensor_msgs/CameraInfo; images and infos in
//                             the URDF's optical frames camera_left_optical and
//                             camera_right_optical (z forward, x right, y down); at
//                             ~camera_rate_hz (sim time) while stereo/enable
//                             is true and an image has a subscriber (a frame costs ~90 ms)
//   cup_holder/image_raw      sensor_msgs/Image mono8, the left camera's view of the cup holder,
//                             at ~camera_rate_hz while the head's tilt is at or below
//                             ~holder_view_tilt_rad (URDF convention: positive = down) and someone
//                             subscribes
//   speech/answer             std_msgs/String       "yes" or "no": the answer of the person asked
//                                                   "... in line?" (once, when they answer)
//   servers_free              stand_in_line_msgs/ServersFree  latched, frame map: per line
//                             that feeds several servers, its post, its servers and which are
//                             free (nobody there or walking there); what the robot would see of
//                             the counters; on a change and every ~people_period_s (none
//                             without such a line)
//   /diagnostics              "<node>: simulation" (ros/diagnostics.h): the achieved real-time
//                             factor, WARN below 80 % of ~realtime_factor
//   sim/cup_in_holder         std_msgs/Bool         latched; true once the attendant put the cup
//   sim/people                visualization_msgs/MarkerArray  ground truth in frame map, every
//                             ~people_period_s: a body cylinder (ns "body") and a facing arrow
//                             (ns "facing") per person, id = world index; green in line, grey
//                             bystander
// Subscribes:
//   base/cmd_vel       geometry_msgs/Twist   the base velocity (linear.x [m/s], angular.z
//                      [rad/s]); the only velocity input: base_control's guarded output. A
//                      non-finite one is logged and ignored; none for ~cmd_timeout_s stops the base
//   joint_states       sensor_msgs/JointState  the head's pan and tilt targets (by joint name)
//   speech/say         std_msgs/String       what the robot says (the attendant hears an order
//                                            for coffee, the person in front a question)
//   stereo/enable      std_msgs/Bool         render the stereo pair (default true)
//   line_state         stand_in_line_msgs/LineState  the robot stands in line when robot_place >= 0
//                      (the nearest service point's line, with robot_place people ahead), and
//                      leaves it when robot_place is -1: the crowd behind then keeps its distance
//                      and the attendant serves it at the head. In a line that feeds several
//                      servers, robot_server >= 0 sends it to that server (when it is the head
//                      and the server is free; else the request is logged and ignored)
// Parameters (private; an unknown one is an error):
//   ~scenario          scenario YAML (data/scenarios/*.yaml; required)
//   ~package_root      the package folder: urdf/xavier.urdf, urdf/xavier_sensors.yaml,
//                      data/personal_space.yaml and the default config/sim.yaml (default: found
//                      above ~scenario, else above ~config; sim.launch sets it)
//   ~simulation, ~crowd, ~base  the options (config/sim.yaml's sections, loaded with <rosparam
//                      command="load">), read key by key; or
//   ~config            sim YAML's path (default: the package root's config/sim.yaml)
//   ~seed              default (or < 0): the scenario's
//   ~realtime_factor   sim seconds per wall second, in [0, 1000] (default 1.0; 0 = as fast as
//                      possible)
//   ~step_s            [s] one step (default: config's simulation.control_period_s)
//   ~camera_rate_hz    [Hz] of sim time, stereo and cup-holder images (default 1.25: 800 ms)
//   ~holder_view_tilt_rad  [rad] see cup_holder/image_raw (default 0.8: the cup-look tilt of
//                      config/behavior.yaml, coffee_task.cup_tilt_rad = -0.82 in the behaviour's
//                      up-positive convention, clamped to the URDF's 0.82 limit, less 0.02)
//   ~cmd_timeout_s     [s] of sim time, in [0.01, 5] (default 0.5)
//   ~people_period_s   [s] of sim time, in [0.01, 60] (default 0.5)
//   ~pan_joint, ~tilt_joint  names in joint_states (default "pan_joint", "tilt_joint")
// A scenario or config the simulator rejects stops the node (RunNode: one ROS_FATAL line, exit 1).

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/sim/robot_model.h"
#include "stand_in_line/sim/simulation.h"
#include "stand_in_line_msgs/LineState.h"
#include "stand_in_line_msgs/ServersFree.h"

namespace stand_in_line_ros {

// Ground-truth people of `sim` as markers in frame "map" (see sim/people above).
visualization_msgs::MarkerArray SimPeopleMarkers(const stand_in_line::sim::Simulation& sim,
                                                 const ros::Time& stamp);
// The lines of `sim` that feed several servers, with which servers are free (servers_free above).
stand_in_line_msgs::ServersFree SimServersFree(const stand_in_line::sim::Simulation& sim,
                                               const ros::Time& stamp);

class SimNode {
 public:
  // Throws (OptionError, std::runtime_error) on a bad parameter, scenario or config.
  SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

 private:
  // What the callbacks hand to the stepping thread (which alone touches the Simulation).
  struct Inbox {
    double v = 0, w = 0;
    double cmd_time = -1e300;  // [s] sim time of the last base/cmd_vel
    std::optional<double> pan, tilt;
    std::vector<std::string> said;
    std::optional<int> line_place;  // robot_place of the last line_state (-1: not in line)
    bool line_state_new = false;
    int line_server = -1;  // robot_server of the last line_state (-1: none)
  };

  void OnCmdVel(const geometry_msgs::Twist& twist);
  void OnJointStates(const sensor_msgs::JointState& joints);
  void OnSay(const std_msgs::String& text);
  void OnEnable(const std_msgs::Bool& enable);
  void OnLineState(const stand_in_line_msgs::LineState& state);

  void Run();  // the stepping thread
  void ApplyInbox();
  void PublishStep();
  void PublishCameras();

  std::shared_ptr<const stand_in_line::sim::RobotModel> robot_;
  std::unique_ptr<stand_in_line::sim::Simulation> sim_;
  double realtime_factor_ = 1.0;
  // The "simulation" diagnostic: the real-time factor achieved since its last update.
  void SimulationStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  double diag_sim_ = 0.0, diag_wall_ = -1.0;  // sim and wall time at the last update [s]
  std::unique_ptr<stand_in_line_ros::NodeDiagnostics> health_;
  double camera_period_s_ = 0.8;
  double holder_view_tilt_rad_ = 0.8;
  double cmd_timeout_s_ = 0.5;
  double people_period_s_ = 0.5;
  std::string pan_joint_, tilt_joint_;
  double next_camera_ = 0, next_people_ = 0;
  bool cup_published_ = false;
  std::optional<stand_in_line_msgs::ServersFree> servers_published_;  // the last one sent

  std::mutex mutex_;  // guards inbox_ and the sim time the callbacks read
  Inbox inbox_;
  double now_ = 0;  // [s] sim time, copy for the callbacks
  std::atomic<bool> stereo_enabled_{true};
  std::atomic<bool> stop_{false};

  ros::Publisher clock_pub_, odom_pub_, scan_pub_, bump_pub_, answer_pub_, cup_pub_, people_pub_,
      servers_pub_;
  std::vector<ros::Publisher> sonar_pubs_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_, holder_pub_;
  ros::Subscriber cmd_sub_, joints_sub_, say_sub_, enable_sub_, line_sub_;
  tf2_ros::TransformBroadcaster tf_;
  std::thread thread_;
};

}  // namespace stand_in_line_ros
