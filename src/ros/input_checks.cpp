#include "stand_in_line/ros/input_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <tf2/utils.h>

#include "stand_in_line/ros/conversions.h"

namespace stand_in_line_ros {

namespace {

std::string Text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

bool Refuse(std::string* why, const std::string& text) {
  *why = text;
  return false;
}

bool Finite(const stand_in_line::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

bool UnitQuaternion(const geometry_msgs::Quaternion& q) {
  const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  return std::isfinite(n2) && std::abs(n2 - 1.0) <= 1e-3;
}

}  // namespace

bool HeadFromJointState(const sensor_msgs::JointState& joints, const std::string& pan_joint,
                        const stand_in_line::control::JointRange& pan,
                        const std::string& tilt_joint,
                        const stand_in_line::control::JointRange& tilt,
                        stand_in_line::perception::CameraMount* mount, std::string* why) {
  if (joints.name.size() != joints.position.size()) {
    return Refuse(why, "position: " + std::to_string(joints.position.size()) + " positions for " +
                           std::to_string(joints.name.size()) + " names");
  }
  constexpr double kSlack = 1e-3;  // [rad] the controller stops on the limit, rounding aside
  stand_in_line::perception::CameraMount next = *mount;
  for (size_t i = 0; i < joints.name.size(); ++i) {
    const bool is_pan = joints.name[i] == pan_joint;
    if (!is_pan && joints.name[i] != tilt_joint) continue;
    const stand_in_line::control::JointRange& range = is_pan ? pan : tilt;
    const double p = joints.position[i];
    if (!(std::isfinite(p) && p >= range.lower - kSlack && p <= range.upper + kSlack)) {
      return Refuse(why, "position[" + std::to_string(i) + "] (" + joints.name[i] +
                             ") = " + Text(p) + " rad is not within the joint's limits [" +
                             Text(range.lower) + ", " + Text(range.upper) + "]");
    }
    (is_pan ? next.pan_rad : next.tilt_rad) = p;
  }
  *mount = next;
  return true;
}

stand_in_line::Pose2 RespawnStart(const stand_in_line::Pose2& initial,
                                  const std::vector<double>& saved,
                                  const stand_in_line::Pose2& odometry, double max_carry_m,
                                  std::string* why) {
  why->clear();
  if (saved.empty()) return initial;
  if (saved.size() != 6 ||
      !std::all_of(saved.begin(), saved.end(), [](double v) { return std::isfinite(v); })) {
    *why = "~initial_pose_odom is not 6 finite numbers: ignored";
    return initial;
  }
  // The parameter server keeps doubles to ~1e-15; anything farther is another pose.
  constexpr double kSame = 1e-6;
  if (std::abs(saved[0] - initial.x) > kSame || std::abs(saved[1] - initial.y) > kSame ||
      std::abs(saved[2] - initial.yaw) > kSame) {
    *why = "~initial_pose_odom belongs to another ~initial_pose: ignored";
    return initial;
  }
  const stand_in_line::Pose2 saved_odometry{saved[3], saved[4], saved[5]};
  const stand_in_line::Pose2 motion = stand_in_line::Relative(saved_odometry, odometry);
  const double moved = std::hypot(motion.x, motion.y);
  if (!(moved <= max_carry_m)) {
    *why = "the odometry moved " + Text(moved) + " m since ~initial_pose was saved, more than " +
           Text(max_carry_m) + " m (restarted?): starting at ~initial_pose";
    return initial;
  }
  return stand_in_line::DeadReckon(initial, saved_odometry, odometry);
}

bool CheckInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg,
                      const std::string& map_frame,
                      const stand_in_line::navigation::OccupancyMap& map,
                      stand_in_line::Pose2* pose, Eigen::Vector3d* variance, std::string* why) {
  if (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame) {
    return Refuse(why, "header.frame_id '" + msg.header.frame_id + "' is not the map frame '" +
                           map_frame + "'");
  }
  const geometry_msgs::Point& p = msg.pose.pose.position;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    return Refuse(why, "pose.pose.position (" + Text(p.x) + ", " + Text(p.y) + ", " + Text(p.z) +
                           ") is not finite");
  }
  if (!UnitQuaternion(msg.pose.pose.orientation)) {
    return Refuse(why, "pose.pose.orientation is not a finite unit quaternion");
  }
  const stand_in_line::Pose2 candidate = FromRos(msg.pose.pose);
  if (!Finite(candidate)) return Refuse(why, "pose.pose is not finite");
  // Far coordinates first: the map's cell index of 1e300 m is no integer.
  constexpr double kFar = 1e6;  // [m]
  const stand_in_line::navigation::CellState cell =
      std::abs(candidate.x) < kFar && std::abs(candidate.y) < kFar
          ? map.StateAt({candidate.x, candidate.y})
          : stand_in_line::navigation::CellState::kUnknown;
  if (cell != stand_in_line::navigation::CellState::kFree) {
    return Refuse(why, "pose.pose.position (" + Text(candidate.x) + ", " + Text(candidate.y) +
                           ") is " +
                           (cell == stand_in_line::navigation::CellState::kOccupied
                                ? "in a wall"
                                : "off the map or in unknown space"));
  }
  const Eigen::Matrix3d c = PlanarCovarianceFromRos(msg.pose.covariance);
  const char* names[3] = {"x", "y", "yaw"};
  const double limits[3] = {kMaxInitialVarianceM2, kMaxInitialVarianceM2, kMaxInitialVarianceRad2};
  for (int k = 0; k < 3; ++k) {
    const double v = c(k, k);
    if (!(std::isfinite(v) && v >= 0.0 && v <= limits[k])) {
      return Refuse(why, std::string("pose.covariance: the variance of ") + names[k] + " = " +
                             Text(v) + " is not in [0, " + Text(limits[k]) + "]");
    }
  }
  if (!c.allFinite()) return Refuse(why, "pose.covariance is not finite");
  *pose = candidate;
  *variance = c.diagonal();
  return true;
}

bool ScanToPoints(const sensor_msgs::LaserScan& scan, const stand_in_line::Pose2& mount,
                  std::vector<Eigen::Vector2d>* points, int* nan_beams, std::string* why) {
  points->clear();
  *nan_beams = 0;
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
      !std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) || scan.range_min < 0.0F ||
      !(scan.range_max > scan.range_min)) {
    return Refuse(why, "angle_min " + Text(scan.angle_min) + ", angle_increment " +
                           Text(scan.angle_increment) + ", range_min " + Text(scan.range_min) +
                           ", range_max " + Text(scan.range_max) +
                           ": not finite, or range_max not above range_min >= 0");
  }
  if (scan.ranges.empty()) return Refuse(why, "ranges: empty");
  int valid = 0;
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    double r = scan.ranges[i];
    if (std::isnan(r)) {
      ++*nan_beams;
      continue;
    }
    if (r == -std::numeric_limits<float>::infinity()) r = scan.range_min;  // too near to measure
    if (r < scan.range_min) continue;                                      // invalid
    ++valid;
    if (r > scan.range_max) continue;  // +inf or beyond: no return, a clear beam
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    points->push_back(
        stand_in_line::TransformPoint(mount, Eigen::Vector2d(r * std::cos(a), r * std::sin(a))));
  }
  if (valid == 0) {
    points->clear();
    return Refuse(why, "ranges: none of the " + std::to_string(scan.ranges.size()) + " is valid (" +
                           std::to_string(*nan_beams) + " NaN)");
  }
  return true;
}

bool CheckOdometryPose(const geometry_msgs::Pose& pose, stand_in_line::Pose2* out,
                       std::string* why) {
  const geometry_msgs::Point& p = pose.position;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    return Refuse(why, "pose.pose.position (" + Text(p.x) + ", " + Text(p.y) + ", " + Text(p.z) +
                           ") is not finite");
  }
  if (!UnitQuaternion(pose.orientation)) {
    return Refuse(why, "pose.pose.orientation is not a finite unit quaternion");
  }
  *out = FromRos(pose);
  if (!Finite(*out)) return Refuse(why, "pose.pose is not finite");
  return true;
}

}  // namespace stand_in_line_ros
