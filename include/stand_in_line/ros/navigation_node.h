#pragma once

// navigation: localization on the map, planning and path following (the Navigation module of the
// paper's Figure 12; navigation::ParticleFilter + GridPlanner + Navigator, as the headless trials
// use them), with move_base's interface so that rviz and actionlib clients can send goals.
//
// Localization: Monte Carlo on odometry, laser and sonar against the map at every odometry
// message; while navigation/hold_localization is true the estimate is carried on by odometry
// alone from where the filter left it (DeadReckon: in line the laser sees mostly
// legs, and the filter drifts there), and when it turns false the filter restarts around that
// pose. The trials do the same (sim::Trial).
//
// Subscribes:
//   odom                        nav_msgs/Odometry     the wheel odometry (frame odom); a reading
//                               that is not finite, or further from the last one than the base
//                               can go in the time between (robot::OdometryGate, ~max_odom_*),
//                               is dropped with a throttled warning; one that jumps and stays is
//                               taken, after 10 readings, as an odometry restart
//   scan, sonar/<i>, bump       the range sensors (range_input.h; mounts from tf)
//   base/blocked                std_msgs/Bool         base_control stopped a translation
//   navigation/hold_localization  std_msgs/Bool       see above
//   initialpose                 geometry_msgs/PoseWithCovarianceStamped  (rviz's 2D Pose
//                               Estimate, frame map): the filter restarts there with the
//                               message's standard deviations (~initial_spread_* when zero);
//                               refused with a throttled warning when not in the map frame,
//                               not finite, off the map or in a wall, or when a variance is not
//                               finite, negative, or above 100 m^2 (x, y) / 10 rad^2 (yaw)
//                               (ros/input_checks.h: CheckInitialPose)
//   /move_base_simple/goal      geometry_msgs/PoseStamped  (rviz's 2D Nav Goal): sent on as a
//                               move_base action goal
// Publishes:
//   map          nav_msgs/OccupancyGrid  latched, frame map
//   amcl_pose    geometry_msgs/PoseWithCovarianceStamped  the estimate (x, y, yaw covariance)
//   /diagnostics "<node>: localization" (ros/diagnostics.h): ERROR without odometry for 2 s
//   /tf          map -> odom, stamped with the odometry's time + ~transform_tolerance_s
//   plan         nav_msgs/Path           the current plan (frame map), on every (re)plan
//   move_base/current_goal  geometry_msgs/PoseStamped  (latched) the goal being driven to, in map
//                as move_base names it (rviz's Goal display)
//   cmd_vel      geometry_msgs/Twist     only while a goal is active (to base_control); one zero
//                                        Twist when the goal ends
//   particlecloud  geometry_msgs/PoseArray  the filter's particles (frame map), every
//                ~particlecloud_period_s of ROS time with the odometry and after
//                global_localization, while someone subscribes (amcl's topic)
//   map_metadata nav_msgs/MapMetaData    latched: the map's size, resolution and origin
// Services (amcl's and map_server's):
//   global_localization  std_srvs/Empty  spreads the particles uniformly over the map's free cells
//                (ParticleFilter::InitializeUniform: ~config's particle_filter.global_particles,
//                back to particle_filter.particles once converged); the robot must move for them
//                to converge. While navigation/hold_localization is true it takes effect when the
//                hold ends.
//   static_map   nav_msgs/GetMap         the map, as published on `map`
// Action server:
//   move_base    move_base_msgs/MoveBaseAction  target_pose in frame map (or one tf can transform
//                to map); succeeds on arrival (the robot faces the goal's yaw), aborts with the
//                planner's or navigator's reason, preemptable; feedback: the estimate
// Parameters (private; an unknown one is an error):
//   ~map                 map_server YAML; default: the site's map
//   ~site                a site file (robot/site.h), or a simulator scenario (its site): its map;
//                        one of ~map and ~site is required
//   ~initial_pose        [x, y, yaw] in map [m, rad]; default the first odometry pose (the
//                        simulator's odometry starts at the scenario's robot.start). The node
//                        writes its estimate back to ~initial_pose every ~save_pose_period_s
//                        (amcl's save_pose_rate), so that a respawned navigation starts where the
//                        robot is, not at the odometry's origin; with it ~initial_pose_odom,
//                        [x, y, yaw] of that estimate and of the odometry it was taken at, so
//                        that the respawn carries the estimate by the odometry since
//                        (RespawnStart in ros/input_checks.h; not a parameter to set by hand)
//   ~save_pose_period_s  [s] of wall time in [0, 60] (0.5; 0: never)
//   ~initial_spread_m, ~initial_spread_rad  the filter's initial standard deviations (0.1, 0.05)
//   ~particle_filter, ~planner, ~follower, ~base_control, ~navigator  the options
//                        (config/navigation.yaml's sections: <rosparam command="load"
//                        file="config/navigation.yaml"/>), read key by key; or
//   ~config              that YAML's path, instead; neither: built-in defaults
//   dynamic_reconfigure (cfg/Navigation.cfg): the follower's speeds and goal tolerances and the
//                        planner's clearances, live; a change during a goal re-plans it
//   ~sonars              in [0, 64] (24), ~base_frame ("base_link"), ~odom_frame ("odom"),
//                        ~map_frame ("map")
//   ~transform_tolerance_s  [s] in [0, 5] (0.1)
//   ~particlecloud_period_s  [s] in [0.01, 60] (0.5)
//   ~readings_timeout_s  [s] in [0.01, 10]: range readings older than this are not used by the
//                        filter (0.5)
//   ~max_odom_speed_m_s, ~max_odom_turn_rad_s  in [0.01, 100]: the fastest odometry believed
//                        (1.0 m/s, 3.0 rad/s; robot::OdometryGateOptions)
//   ~initial_spread_m in [0, 10], ~initial_spread_rad in [0, pi]; ~initial_pose on a free cell
// A parameter out of its range is refused (one FATAL line naming it, exit 1).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "stand_in_line/NavigationConfig.h"
#include "stand_in_line/navigation/navigator.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/navigation/particle_filter.h"
#include "stand_in_line/robot/localizer.h"
#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/ros/range_input.h"
#include "stand_in_line/ros/reconfigure.h"

namespace stand_in_line_ros {

class NavigationNode {
 public:
  NavigationNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  void OnOdom(const nav_msgs::Odometry& odom);
  // The filter's start at the first odometry: ~initial_pose (carried by the odometry since it was
  // saved, when the node saved it: RespawnStart), else the odometry pose itself.
  stand_in_line::Pose2 StartPose(const stand_in_line::Pose2& odometry) const;
  void OnHold(const std_msgs::Bool& hold);
  void OnInitialPose(const geometry_msgs::PoseWithCovarianceStamped& pose);
  void OnSimpleGoal(const geometry_msgs::PoseStamped& goal);
  void OnGoal();
  void OnPreempt();
  void StepNavigator(const ros::Time& stamp);
  void Stop();
  void PublishPlan(const ros::Time& stamp);
  bool OnGlobalLocalization(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  bool OnStaticMap(nav_msgs::GetMap::Request& request, nav_msgs::GetMap::Response& response);
  void PublishParticles(const ros::Time& stamp);
  void LocalizationStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  // Puts the follower's and planner's values of `config` in use (a new navigator; an active goal
  // is re-planned). Throws OptionError, changing nothing, when they fail validation.
  void ApplyReconfigure(stand_in_line::NavigationConfig config);
  // The fields cfg/Navigation.cfg tunes, both ways (BindField).
  static void BindReconfigure(stand_in_line::NavigationConfig& c,
                              stand_in_line::navigation::NavigationOptions& o, bool to_options);

  stand_in_line::navigation::OccupancyMap map_;
  stand_in_line::navigation::NavigationOptions options_;
  std::unique_ptr<stand_in_line::robot::Localizer> localizer_;
  stand_in_line::robot::OdometryGate odometry_gate_;
  std::unique_ptr<stand_in_line::navigation::Navigator> navigator_;
  std::optional<stand_in_line::Pose2> initial_pose_;
  Eigen::Vector3d spread_ = Eigen::Vector3d(0.1, 0.1, 0.05);
  std::string base_frame_, odom_frame_, map_frame_;
  double transform_tolerance_s_ = 0.1;
  double readings_timeout_s_ = 0.5;
  double particlecloud_period_s_ = 0.5;  // [s] of ROS time between particlecloud messages
  ros::Time next_particlecloud_, last_particlecloud_;
  nav_msgs::OccupancyGrid grid_;  // the map as published (map, static_map)

  bool have_odom_ = false;
  ros::Time last_odom_;  // ROS time the last odometry was taken
  std::unique_ptr<NodeDiagnostics> health_;
  ros::WallTimer save_pose_timer_;
  stand_in_line::Pose2 estimate_;        // map frame, at the last odometry
  stand_in_line::Pose2 estimate_odom_;   // the odometry pose estimate_ was taken at
  std::vector<double> saved_with_odom_;  // ~initial_pose_odom at start-up
  bool hold_ = false;                    // navigation/hold_localization
  bool base_blocked_ = false;
  bool active_ = false;
  stand_in_line::Pose2 goal_;  // map frame, while active_
  int simple_goals_ = 0;
  std::unique_ptr<Reconfigure<stand_in_line::NavigationConfig>> reconfigure_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::unique_ptr<RangeInput> ranges_;
  ros::Publisher map_pub_, pose_pub_, plan_pub_, cmd_pub_, simple_goal_pub_, goal_pub_,
      particles_pub_, metadata_pub_;
  ros::ServiceServer global_srv_, static_map_srv_;
  ros::Subscriber odom_sub_, hold_sub_, initial_sub_, simple_goal_sub_, blocked_sub_;
  std::unique_ptr<actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>> server_;
};

}  // namespace stand_in_line_ros
