#pragma once

// The laser strip and the sonar ring as the core's RangeReadings (base_link), for the
// nodes that guard and navigate the base (base_control, navigation). Shared here so that both
// read the sensors the same way.
//
// Subscribes (relative names, in the node's namespace):
//   scan        sensor_msgs/LaserScan  a return r at angle a becomes the base_link point of (r cos
//               a, r sin a) in the scan's frame; +inf (or > range_max) is no return, -inf a return
//               at range_min (REP-117); a NaN beam is skipped with a throttled warning naming the
//               count. A scan with no ranges, none valid or a non-finite geometry is dropped
//               (input_checks.h: ScanToPoints): the laser then turns stale, it is not clear
//   sonar/<i>   sensor_msgs/Range      i = 0..sonars-1; range from the transducer, >= max_range
//               is no echo (kept: the core treats max range as "nothing there")
//   bump        std_msgs/Bool
// The sensors' mounts come from tf (base_frame <- the message's frame, latest; the URDF's fixed
// joints through robot_state_publisher) and are cached per frame.

#include <map>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>

#include "stand_in_line/behavior/range_sensing.h"
#include "stand_in_line/common/geometry.h"
#include "stand_in_line/ros/diagnostics.h"

namespace stand_in_line_ros {

class RangeInput {
 public:
  // `tf` must outlive this object.
  RangeInput(ros::NodeHandle nh, int sonars, std::string base_frame, const tf2_ros::Buffer* tf);

  // The newest laser returns and sonar readings (base_link). Their time [s]: the oldest of the
  // scan's and the sonar readings' stamps (-inf until each has arrived at least once), so that a
  // stale sensor makes the whole reading stale.
  const stand_in_line::RangeReadings& Readings() const { return readings_; }
  double Time() const;
  bool Bumped() const { return bumped_; }
  bool HaveScan() const { return scan_time_ > -1e300; }
  // Ticks `scan` on every scan message and `sonar` on every sonar/<i> message received, valid or
  // not (either may be null); both must outlive this object.
  void CountArrivals(TopicRate* scan, TopicRate* sonar) {
    scan_rate_ = scan;
    sonar_rate_ = sonar;
  }

 private:
  void OnScan(const sensor_msgs::LaserScan& scan);
  void OnSonar(int index, const sensor_msgs::Range& range);
  // The pose of `frame` in base_frame_ (x, y, yaw), false when tf does not have it yet.
  bool Mount(const std::string& frame, stand_in_line::Pose2* mount, Eigen::Vector2d* xy);

  std::string base_frame_;
  const tf2_ros::Buffer* tf_;
  std::map<std::string, stand_in_line::Pose2> mounts_;
  stand_in_line::RangeReadings readings_;
  std::vector<double> sonar_times_;
  double scan_time_ = -1e301;
  bool bumped_ = false;
  TopicRate* scan_rate_ = nullptr;
  TopicRate* sonar_rate_ = nullptr;
  ros::Subscriber scan_sub_, bump_sub_;
  std::vector<ros::Subscriber> sonar_subs_;
};

}  // namespace stand_in_line_ros
