#pragma once

// The checks the nodes make on what arrives on their topics before any of it reaches the core:
// each takes one message, fills what the core needs when the message is sound, and otherwise
// returns false with `why` naming the field and its value (the node logs it, throttled, with the
// topic, and drops the message). Pure functions, no node handle, no clock: tested in
// test/ros/input_checks_test.cpp.

#include <string>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <Eigen/Core>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/perception/camera.h"

namespace stand_in_line_ros {

// The head's joints in a joint_states message: when it names `pan_joint` or `tilt_joint`, their
// positions must be finite and within `pan` / `tilt` (the URDF's limits, +-1e-3 rad), and the
// message must have as many positions as names. A sound message sets mount->pan_rad / tilt_rad
// (the joints it names; a message naming neither changes nothing and is sound); a bad one
// changes nothing at all.
bool HeadFromJointState(const sensor_msgs::JointState& joints, const std::string& pan_joint,
                        const stand_in_line::control::JointRange& pan,
                        const std::string& tilt_joint,
                        const stand_in_line::control::JointRange& tilt,
                        stand_in_line::perception::CameraMount* mount, std::string* why);

// What an initialpose may be: in `map_frame` (an empty frame_id counts as it), a finite pose on a
// free cell of `map` (not off the map, not in a wall or unknown space), and variances of x, y and
// yaw that are finite, >= 0 and at most kMaxInitialVariance* (0 = "use the node's default
// spread", as rviz's 2D Pose Estimate sends). Sets *pose and *variance (x, y, yaw).
constexpr double kMaxInitialVarianceM2 = 100.0;   // [m^2] sigma 10 m: beyond it, it is no pose
constexpr double kMaxInitialVarianceRad2 = 10.0;  // [rad^2] sigma ~pi: any heading
bool CheckInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg,
                      const std::string& map_frame,
                      const stand_in_line::navigation::OccupancyMap& map,
                      stand_in_line::Pose2* pose, Eigen::Vector3d* variance, std::string* why);

// A laser scan's returns in base_link (the scan's frame at `mount`). REP-117: +inf (or a finite
// range beyond range_max) is no return, -inf is an object nearer than range_min (a return at
// range_min: the guard must see it), NaN and finite ranges below range_min are invalid. False
// (the scan tells nothing, it must count as stale, not as a clear view) when the geometry is not
// finite (angle_min, angle_increment, range_min, range_max), when there are no ranges, or when
// every range is invalid; `nan_beams` counts the NaN ranges of a scan that is otherwise used.
bool ScanToPoints(const sensor_msgs::LaserScan& scan, const stand_in_line::Pose2& mount,
                  std::vector<Eigen::Vector2d>* points, int* nan_beams, std::string* why);

// Where a respawned navigation starts. `initial` is ~initial_pose; `saved` is ~initial_pose_odom,
// which the node writes with it: [x, y, yaw] of that estimate and [x, y, yaw] of the odometry it
// was taken at. The estimate is up to a save period old and the base may have driven on since (at
// 0.2 m/s and 4x real time, 0.4 m in half a second of wall time: enough to put a door's jambs
// inside its opening), so when `saved` belongs to `initial` (nobody has set ~initial_pose since)
// the start is the estimate dead-reckoned by the odometry's motion since. `initial` itself when
// `saved` is empty, malformed, of another pose, or the motion is longer than `max_carry_m` (the
// odometry restarted, or it is another run's); *why says which (empty when carried or empty).
stand_in_line::Pose2 RespawnStart(const stand_in_line::Pose2& initial,
                                  const std::vector<double>& saved,
                                  const stand_in_line::Pose2& odometry, double max_carry_m,
                                  std::string* why);

// Odometry as the navigation node takes it: a finite pose with a unit quaternion (+-1e-3).
bool CheckOdometryPose(const geometry_msgs::Pose& pose, stand_in_line::Pose2* out,
                       std::string* why);

}  // namespace stand_in_line_ros
