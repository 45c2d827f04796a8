#include "stand_in_line/ros/range_input.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <tf2/utils.h>

#include "stand_in_line/ros/input_checks.h"

namespace stand_in_line_ros {

using stand_in_line::Pose2;
using stand_in_line::SonarReading;

RangeInput::RangeInput(ros::NodeHandle nh, int sonars, std::string base_frame,
                       const tf2_ros::Buffer* tf)
    : base_frame_(std::move(base_frame)), tf_(tf) {
  readings_.sonar.resize(static_cast<size_t>(std::max(0, sonars)));
  sonar_times_.assign(readings_.sonar.size(), -1e301);
  scan_sub_ = nh.subscribe("scan", 5, &RangeInput::OnScan, this);
  bump_sub_ = nh.subscribe<std_msgs::Bool>(
      "bump", 5, [this](const std_msgs::BoolConstPtr& b) { bumped_ = b->data; });
  for (int i = 0; i < sonars; ++i) {
    sonar_subs_.push_back(nh.subscribe<sensor_msgs::Range>(
        "sonar/" + std::to_string(i), 5,
        [this, i](const sensor_msgs::RangeConstPtr& r) { OnSonar(i, *r); }));
  }
}

double RangeInput::Time() const {
  double t = scan_time_;
  for (double s : sonar_times_) t = std::min(t, s);
  return t;
}

bool RangeInput::Mount(const std::string& frame, Pose2* mount, Eigen::Vector2d* xy) {
  auto it = mounts_.find(frame);
  if (it == mounts_.end()) {
    geometry_msgs::TransformStamped t;
    try {
      t = tf_->lookupTransform(base_frame_, frame, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "%s: no transform %s <- %s yet (%s); reading dropped",
                        ros::this_node::getName().c_str(), base_frame_.c_str(), frame.c_str(),
                        e.what());
      return false;
    }
    const Pose2 p{t.transform.translation.x, t.transform.translation.y,
                  tf2::getYaw(t.transform.rotation)};
    it = mounts_.emplace(frame, p).first;
  }
  *mount = it->second;
  *xy = Eigen::Vector2d(mount->x, mount->y);
  return true;
}

void RangeInput::OnScan(const sensor_msgs::LaserScan& scan) {
  if (scan_rate_ != nullptr) scan_rate_->Tick();
  Pose2 mount;
  Eigen::Vector2d xy;
  if (!Mount(scan.header.frame_id, &mount, &xy)) return;
  std::vector<Eigen::Vector2d> points;
  int nans = 0;
  std::string why;
  if (!ScanToPoints(scan, mount, &points, &nans, &why)) {
    // It tells nothing: the laser's last time stays, so that it turns stale as a silent laser
    // does (base_control then stops), instead of reading as a clear view.
    ROS_WARN_THROTTLE(5.0, "%s: %s dropped (the laser counts as stale): %s",
                      ros::this_node::getName().c_str(), scan_sub_.getTopic().c_str(), why.c_str());
    return;
  }
  if (nans > 0) {
    ROS_WARN_THROTTLE(5.0, "%s: %s has %d NaN ranges of %zu; those beams are skipped",
                      ros::this_node::getName().c_str(), scan_sub_.getTopic().c_str(), nans,
                      scan.ranges.size());
  }
  readings_.laser = std::move(points);
  scan_time_ = scan.header.stamp.toSec();
}

void RangeInput::OnSonar(int index, const sensor_msgs::Range& range) {
  if (sonar_rate_ != nullptr) sonar_rate_->Tick();
  if (!std::isfinite(range.range)) {
    ROS_WARN_THROTTLE(5.0, "%s: sonar/%d range %g is not finite; skipped",
                      ros::this_node::getName().c_str(), index, range.range);
    return;
  }
  Pose2 mount;
  Eigen::Vector2d xy;
  if (!Mount(range.header.frame_id, &mount, &xy)) return;
  readings_.sonar[static_cast<size_t>(index)] =
      stand_in_line::SonarFromTransducer(xy, mount.yaw, range.range);
  sonar_times_[static_cast<size_t>(index)] = range.header.stamp.toSec();
}

}  // namespace stand_in_line_ros
